# the design's modes
format: trike-check/1
model: default   # the embedded auto-rickshaw
set:
  steering.damping: "3.5"   # a stiffer damper
  steering.trail: "0.08"
modes:
  - speed: 5
    label: 'weave'
    frequency_hz: 1.1300157971144262    # was 1.0
    damping: 0.2913515108335886
    tolerance:
      frequency: {rel: 0.05}
    shape: {steer: [1, 0], roll: [0.66, -112.9], yaw_rate: [0.351, -16.4], lateral_velocity: [0.226, 43], wheel_rear_right: [0.0549, 86.4], wheel_rear_left: [0.0549, -93.6]}
