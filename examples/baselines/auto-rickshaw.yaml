format: "trike-check/1"
model: "../auto-rickshaw.yaml"
sweep:
  from: 4
  to: 14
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
- speed: 4
  label: "steer"
  frequency_hz: 0.4674159695223662
  damping: 1
  shape: {steer: [1, 0], yaw_rate: [0.708, 0], roll: [0.156, 0], lateral_velocity: [0.111, 0]}
- speed: 4
  label: "weave"
  frequency_hz: 1.15344937656962
  damping: 0.30231898218792336
  shape: {steer: [1, 0], roll: [0.581, -106.6], yaw_rate: [0.276, -11.4], lateral_velocity: [0.164, 40.4]}
- speed: 4
  label: "bounce"
  frequency_hz: 1.487661112600825
  damping: 0.2073442915986485
  shape: {heave: [1, 0], pitch: [0.65, -178.6], wheel_front: [0.216, 24.6], wheel_rear_right: [0.0841, 23.6], wheel_rear_left: [0.0841, 23.6]}
- speed: 4
  label: "pitch"
  frequency_hz: 1.9200191300449423
  damping: 0.271287231010515
  shape: {pitch: [1, 0], heave: [0.398, 1.6], wheel_rear_right: [0.174, 32.7], wheel_rear_left: [0.174, 32.7], wheel_front: [0.108, -149.4]}
- speed: 4
  label: "weave 2"
  frequency_hz: 5.079227437181428
  damping: 0.9879894811024024
  shape: {steer: [1, 0], tyre_force_y_front: [0.127, 162.9], roll: [0.0963, -76.2], lateral_velocity: [0.0666, 90.4]}
- speed: 4
  label: "wobble"
  frequency_hz: 5.817821189445002
  damping: 0.10993960917372037
  shape: {steer: [1, 0], tyre_force_y_front: [0.249, -2.3]}
- speed: 4
  label: "wheel hop rear_left+rear_right (anti-phase)"
  frequency_hz: 15.245081806722583
  damping: 0.41063483464743444
  shape: {wheel_rear_left: [1, 0], wheel_rear_right: [1, -180], roll: [0.16, -110.3], tyre_force_y_front: [0.143, 77.4], lateral_velocity: [0.0807, 8.8], steer: [0.0707, -13.1]}
- speed: 4
  label: "wheel hop rear_left+rear_right (in phase)"
  frequency_hz: 15.353235991319533
  damping: 0.4134227227439144
  shape: {wheel_rear_right: [1, 0], wheel_rear_left: [1, 0], pitch: [0.0543, -120.4], wheel_front: [0.0523, -167.6]}
- speed: 4
  label: "wheel hop front"
  frequency_hz: 16.70268376443194
  damping: 0.3114192809226735
  shape: {wheel_front: [1, 0]}
- speed: 8.33
  label: "weave"
  frequency_hz: 1.082220548494217
  damping: 0.24110860108405682
  shape: {steer: [1, 0], roll: [0.865, -137.3], yaw_rate: [0.573, -32.5], lateral_velocity: [0.522, 40.5], wheel_rear_right: [0.0731, 61], wheel_rear_left: [0.0731, -119]}
- speed: 8.33
  label: "bounce"
  frequency_hz: 1.4876611126008217
  damping: 0.20734429159864878
  shape: {heave: [1, 0], pitch: [0.65, -178.6], wheel_front: [0.216, 24.6], wheel_rear_right: [0.0841, 23.6], wheel_rear_left: [0.0841, 23.6]}
- speed: 8.33
  label: "roll (real)"
  frequency_hz: 1.698594467585042
  damping: 1
  shape: {roll: [1, 0], lateral_velocity: [0.52, 180], yaw_rate: [0.384, 0]}
- speed: 8.33
  label: "roll (real) 2"
  frequency_hz: 1.8897741775995713
  damping: 1
  shape: {roll: [1, 0], lateral_velocity: [0.552, 180], yaw_rate: [0.338, 0], steer: [0.114, 180]}
- speed: 8.33
  label: "pitch"
  frequency_hz: 1.9200191300449414
  damping: 0.27128723101051483
  shape: {pitch: [1, 0], heave: [0.398, 1.6], wheel_rear_left: [0.174, 32.7], wheel_rear_right: [0.174, 32.7], wheel_front: [0.108, -149.4]}
- speed: 8.33
  label: "wobble"
  frequency_hz: 5.781193781122889
  damping: 0.12977721197029074
  shape: {steer: [1, 0], tyre_force_y_front: [0.245, 0.3]}
- speed: 8.33
  label: "steer"
  frequency_hz: 8.786544814651009
  damping: 1
  shape: {steer: [1, 0], tyre_force_y_front: [0.477, -180], roll: [0.0567, 180]}
- speed: 8.33
  label: "wheel hop rear_left+rear_right (anti-phase)"
  frequency_hz: 15.268470025185172
  damping: 0.41315679296292734
  shape: {wheel_rear_right: [1, 0], wheel_rear_left: [1, 180], roll: [0.161, 64.8], tyre_force_y_front: [0.143, -85.5], lateral_velocity: [0.0805, -178.6]}
- speed: 8.33
  label: "wheel hop rear_left+rear_right (in phase)"
  frequency_hz: 15.353235991319533
  damping: 0.41342272274391456
  shape: {wheel_rear_left: [1, 0], wheel_rear_right: [1, 0], pitch: [0.0543, -120.4], wheel_front: [0.0523, -167.6]}
- speed: 8.33
  label: "wheel hop front"
  frequency_hz: 16.70268376443189
  damping: 0.3114192809226736
  shape: {wheel_front: [1, 0]}
- speed: 14
  label: "yaw/sideslip"
  frequency_hz: 1.0796206998288802
  damping: 0.1705875268104141
  shape: {lateral_velocity: [1, 0], roll: [0.894, 163.6], steer: [0.877, -30], yaw_rate: [0.673, -80.6], wheel_rear_left: [0.0772, -178.4], wheel_rear_right: [0.0772, 1.6]}
- speed: 14
  label: "bounce"
  frequency_hz: 1.487661112600824
  damping: 0.207344291598649
  shape: {heave: [1, 0], pitch: [0.65, -178.6], wheel_front: [0.216, 24.6], wheel_rear_left: [0.0841, 23.6], wheel_rear_right: [0.0841, 23.6]}
- speed: 14
  label: "roll"
  frequency_hz: 1.8103471368524378
  damping: 0.7612299387108488
  shape: {roll: [1, 0], lateral_velocity: [0.651, 128.7], steer: [0.39, 107.3], yaw_rate: [0.18, 10.4], wheel_rear_right: [0.0605, -146.1], wheel_rear_left: [0.0605, 33.9]}
- speed: 14
  label: "pitch"
  frequency_hz: 1.9200191300449432
  damping: 0.2712872310105148
  shape: {pitch: [1, 0], heave: [0.398, 1.6], wheel_rear_left: [0.174, 32.7], wheel_rear_right: [0.174, 32.7], wheel_front: [0.108, -149.4]}
- speed: 14
  label: "wobble"
  frequency_hz: 5.716060173760438
  damping: 0.1326644516276957
  shape: {steer: [1, 0], tyre_force_y_front: [0.24, 1]}
- speed: 14
  label: "tyre lag front"
  frequency_hz: 14.78283486411908
  damping: 1
  shape: {tyre_force_y_front: [1, 0], steer: [0.684, 180]}
- speed: 14
  label: "wheel hop rear_left+rear_right (anti-phase)"
  frequency_hz: 15.280231790998757
  damping: 0.4136126412563917
  shape: {wheel_rear_left: [1, 0], wheel_rear_right: [1, -180], roll: [0.16, -116.5], tyre_force_y_front: [0.123, 117.7], lateral_velocity: [0.0792, -0.5]}
- speed: 14
  label: "wheel hop rear_left+rear_right (in phase)"
  frequency_hz: 15.353235991319508
  damping: 0.4134227227439146
  shape: {wheel_rear_left: [1, 0], wheel_rear_right: [1, 0], pitch: [0.0543, -120.4], wheel_front: [0.0523, -167.6]}
- speed: 14
  label: "wheel hop front"
  frequency_hz: 16.702683764431903
  damping: 0.3114192809226738
  shape: {wheel_front: [1, 0]}
critical_speeds:
- label: "steer"
  kind: "complex to real"
  speed: 5.275041607965621
- label: "roll (real) 2"
  kind: "real to complex"
  speed: 8.347159460807095
