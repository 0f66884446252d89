duration: 10
step: 0.01
