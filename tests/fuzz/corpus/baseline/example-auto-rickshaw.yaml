format: "trike-check/1"
model: "default"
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
- speed: 4
  label: "weave"
  frequency_hz: 1.15344937656962
  damping: 0.30231898218792336
- speed: 4
  label: "bounce"
  frequency_hz: 1.487661112600825
  damping: 0.2073442915986485
- speed: 4
  label: "pitch"
  frequency_hz: 1.9200191300449423
  damping: 0.271287231010515
- speed: 4
  label: "weave 2"
  frequency_hz: 5.079227437181428
  damping: 0.9879894811024024
- speed: 4
  label: "wobble"
  frequency_hz: 5.817821189445002
  damping: 0.10993960917372037
- speed: 4
  label: "wheel hop rear_left+rear_right (anti-phase)"
  frequency_hz: 15.245081806722583
  damping: 0.41063483464743444
- speed: 4
  label: "wheel hop rear_left+rear_right (in phase)"
  frequency_hz: 15.353235991319533
  damping: 0.4134227227439144
- speed: 4
  label: "wheel hop front"
  frequency_hz: 16.70268376443194
  damping: 0.3114192809226735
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
- speed: 14
  label: "yaw/sideslip"
  frequency_hz: 1.0796206998288802
  damping: 0.1705875268104141
- speed: 14
  label: "bounce"
  frequency_hz: 1.487661112600824
  damping: 0.207344291598649
- speed: 14
  label: "roll"
  frequency_hz: 1.8103471368524378
  damping: 0.7612299387108488
- speed: 14
  label: "pitch"
  frequency_hz: 1.9200191300449432
  damping: 0.2712872310105148
- speed: 14
  label: "wobble"
  frequency_hz: 5.716060173760438
  damping: 0.1326644516276957
- speed: 14
  label: "tyre lag front"
  frequency_hz: 14.78283486411908
  damping: 1
- speed: 14
  label: "wheel hop rear_left+rear_right (anti-phase)"
  frequency_hz: 15.280231790998757
  damping: 0.4136126412563917
- speed: 14
  label: "wheel hop rear_left+rear_right (in phase)"
  frequency_hz: 15.353235991319508
  damping: 0.4134227227439146
- speed: 14
  label: "wheel hop front"
  frequency_hz: 16.702683764431903
  damping: 0.3114192809226738
critical_speeds:
- label: "steer"
  kind: "complex to real"
  speed: 5.275041607965621
- label: "roll (real) 2"
  kind: "real to complex"
  speed: 8.347159460807095
