format: "trike-check/1"
model: "../golden-car.yaml"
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
- speed: 22.22
  label: "bounce"
  frequency_hz: 1.2363033814832238
  damping: 0.33343194906411966
- speed: 22.22
  label: "wheel hop"
  frequency_hz: 10.755436048017621
  damping: 0.3020184984122326
