format: "trike-check/1"
model: "../quarter-car.yaml"
tolerances:
  frequency:
    rel: 0.01
  damping:
    abs: 0.01
  speed:
    rel: 0.01
  gm_db:
    abs: 0.5
  pm_deg:
    abs: 2
modes:
- speed: 8.3300000000000001
  label: "bounce"
  frequency_hz: 1.2658722681953993
  damping: 0.27527803050675742
  shape: {body: [1, 0], wheel: [0.0765, 32.2]}
- speed: 8.3300000000000001
  label: "wheel hop"
  frequency_hz: 13.490841412787127
  damping: 0.24497082498680081
  shape: {wheel: [1, 0], body: [0.0587, -110.1]}
