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
  frequency_hz: 3.03225955382716
  damping: 1
- speed: 6
  label: "camber actuator 2"
  frequency_hz: 4.906192703863523
  damping: 0.9951640135390626
- speed: 12
  label: "camber actuator"
  frequency_hz: 1.5124053581387595
  damping: 1
- speed: 12
  label: "roll"
  frequency_hz: 2.245181655444667
  damping: 0.5566291415134403
- speed: 12
  label: "camber actuator 2"
  frequency_hz: 3.0833775992450905
  damping: 0.8947934049789767
- speed: 20
  label: "yaw/sideslip"
  frequency_hz: 0.7382252847149647
  damping: 1
- speed: 20
  label: "camber actuator"
  frequency_hz: 2.3444896178014867
  damping: 0.8627106061084611
- speed: 20
  label: "roll"
  frequency_hz: 2.521707328005419
  damping: 0.5366154487390976
critical_speeds: []
