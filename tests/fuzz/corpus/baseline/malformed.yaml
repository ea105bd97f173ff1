format: trike-check/1
model: ../golden-car.yaml
modes:
  - {speed: 22.22, label: bounce, frequency_hz: 1.2363, damping: oops}
