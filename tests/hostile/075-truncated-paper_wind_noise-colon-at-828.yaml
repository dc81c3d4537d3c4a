# The paper's forest (scenarios/paper.yaml) under a constant wind and the paper's sensor noise
# (Sec. III.B: standard deviation 0.05 m on positions, 0.001 on the other measured states).
# Two departures from the paper's defaults (docs/model.md, "Observer" and "Tilt compensation"):
#  - observer.design: decoupled places the paper's 13 eigenvalues with a gain whose wind
#    estimate corrects from the velocity innovations (noise 0.001) and not from the positions
#    (noise 0.05): the wind estimate's RMS error drops from about 0.15 to 0.03 m/s^2;
#  - controller.tilt_compensation: true, so the tilt needed against the wind does not cost
#    vertical thrust the linear model does not know about (which the observer would otherwise
#    book as a vertical wind of about -g (phi^2 + theta^2)/2).
name: paper_wind_noise
seed: