format: "trike-check/1"
model: "../tadpole.yaml"
sweep:
  from: 6
  to: 20
  points: 40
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
- speed: 6
  label: "roll"
  frequency_hz: 1.9976985068683641
  damping: 0.4586987580419129
- speed: 6
  label: "camber actuator"
  frequency_hz: 3.0322595538271599
  damping: 1
- speed: 6
  label: "camber actuator"
  frequency_hz: 4.9061927038635229
  damping: 0.99516401353906259
- speed: 12
  label: "camber actuator"
  frequency_hz: 1.5124053581387595
  damping: 1
- speed: 12
  label: "roll"
  frequency_hz: 2.2451816554446671
  damping: 0.55662914151344034
- speed: 12
  label: "camber actuator"
  frequency_hz: 3.0833775992450905
  damping: 0.89479340497897675
- speed: 20
  label: "yaw/sideslip"
  frequency_hz: 0.73822528471496474
  damping: 1
- speed: 20
  label: "camber actuator"
  frequency_hz: 2.3444896178014867
  damping: 0.86271060610846106
- speed: 20
  label: "roll"
  frequency_hz: 2.521707328005419
  damping: 0.53661544873909761
critical_speeds: []
