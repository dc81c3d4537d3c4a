duration: NaN
