# The paper's forest scenario: fly from start (0, 0, 1) to goal (10, 0, 1) m among vertical
# cylinders. This is the default scenario: the library embeds this file byte for byte
# (src/scenario/paper_yaml.cpp; a test compares the two).
#
# Only the name and the obstacles are stated: every other key takes its default from
# include/quadmpc/scenario/scenario.hpp (listed, with units, in scenarios/README.md).
# `quadmpc` writes the fully resolved scenario, every key, beside each run's logs.
#
# Layout: inflated radius = radius + vehicle.radius (0.3) + controller.obstacle_margin (0.1).
# Obstacles 0 and 3 cut the straight start-goal line (y = 0) but are off it (y = 0.4, -0.6),
# so the drone has to go around them without the aligned drone-obstacle-goal deadlock; the
# others line the corridor. Every gap between two inflated cylinders is at least 1.56 m, and
# start and goal are at least 1.6 m from every inflated cylinder.
name: paper_forest
obstacles:
  - {center: [2.5, 0.4], radius: 0.5}
  - {center: [3.6, -2.8], radius: 0.4}
  - {center