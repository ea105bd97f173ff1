format: "trike-check/1"
model: "default"
sweep:
  from: 8.33
  to: 15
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
- speed: 8.33
  label: "weave"
  frequency_hz: 1.082220548494217
  damping: 0.24110860108405682
- speed: 8.33
  label: "bounce"
  frequency_hz: 1.4876611126008217
  damping: 0.20734429159864878
- speed: 8.33
  label: "roll (real)"
  frequency_hz: 1.698594467585042
  damping: 1
- speed: 8.33
  label: "roll (real) 2"
  frequency_hz: 1.8897741775995713
  damping: 1
- speed: 8.33
  label: "pitch"
  frequency_hz: 1.9200191300449414
  damping: 0.27128723101051483
- speed: 8.33
  label: "wobble"
  frequency_hz: 5.781193781122889
  damping: 0.12977721197029074
- speed: 8.33
  label: "steer"
  frequency_hz: 8.786544814651009
  damping: 1
- speed: 8.33
  label: "wheel hop rear_left+rear_right (anti-phase)"
  frequency_hz: 15.268470025185172
  damping: 0.41315679296292734
- speed: 8.33
  label: "wheel hop rear_left+rear_right (in phase)"
  frequency_hz: 15.353235991319533
  damping: 0.41342272274391456
- speed: 8.33
  label: "wheel hop front"
  frequency_hz: 16.70268376443189
  damping: 0.3114192809226736
- speed: 15
  label: "yaw/sideslip"
  frequency_hz: 1.082758212544184
  damping: 0.1628198433531359
- speed: 15
  label: "bounce"
  frequency_hz: 1.4876611126008266
  damping: 0.2073442915986484
- speed: 15
  label: "roll"
  frequency_hz: 1.8068891424743967
  damping: 0.7423185735624442
- speed: 15
  label: "pitch"
  frequency_hz: 1.9200191300449443
  damping: 0.2712872310105139
- speed: 15
  label: "wobble"
  frequency_hz: 5.708062789701335
  damping: 0.1322173950472698
- speed: 15
  label: "wheel hop rear_left+rear_right (anti-phase)"
  frequency_hz: 15.281709707741332
  damping: 0.4136309480673392
- speed: 15
  label: "wheel hop rear_left+rear_right (in phase)"
  frequency_hz: 15.353235991319517
  damping: 0.41342272274391356
- speed: 15
  label: "tyre lag front"
  frequency_hz: 15.844082272146116
  damping: 1
- speed: 15
  label: "wheel hop front"
  frequency_hz: 16.70268376443187
  damping: 0.31141928092267335
critical_speeds:
- label: "roll (real) 2"
  kind: "real to complex"
  speed: 8.347159460807996
