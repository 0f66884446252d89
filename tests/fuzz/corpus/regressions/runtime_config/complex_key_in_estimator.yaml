vehicle: v.yaml
mission: m.yaml
estimator:
  ? [a]
  : 1
