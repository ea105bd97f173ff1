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
  frequency_hz: 0.38215605087731586
  damping: 1
- speed: 4
  label: "weave"
  frequency_hz: 1.4060124701115206
  damping: 0.34283709980424948
- speed: 4
  label: "bounce"
  frequency_hz: 1.4876611126008239
  damping: 0.20734429159864828
- speed: 4
  label: "pitch"
  frequency_hz: 1.9200191300449443
  damping: 0.27128723101051477
- speed: 4
  label: "wobble"
  frequency_hz: 5.2381292905900398
  damping: -0.010711528204497851
- speed: 4
  label: "steer"
  frequency_hz: 6.9801667094080742
  damping: 1
- speed: 4
  label: "yaw/sideslip"
  frequency_hz: 8.2099567506507505
  damping: 1
- speed: 4
  label: "wheel hop rear (anti-phase)"
  frequency_hz: 15.229504785819195
  damping: 0.40982458142459971
- speed: 4
  label: "wheel hop rear (in phase)"
  frequency_hz: 15.35323599131952
  damping: 0.41342272274391362
- speed: 4
  label: "wheel hop front"
  frequency_hz: 16.702683764431871
  damping: 0.31141928092267346
- speed: 8.3300000000000001
  label: "steer"
  frequency_hz: 0.95637985972338491
  damping: 1
- speed: 8.3300000000000001
  label: "roll"
  frequency_hz: 1.3817792268392843
  damping: 0.31892181909444167
- speed: 8.3300000000000001
  label: "bounce"
  frequency_hz: 1.4876611126008235
  damping: 0.20734429159864948
- speed: 8.3300000000000001
  label: "pitch"
  frequency_hz: 1.9200191300449421
  damping: 0.27128723101051405
- speed: 8.3300000000000001
  label: "yaw/sideslip"
  frequency_hz: 3.7106447320172999
  damping: 1
- speed: 8.3300000000000001
  label: "wobble"
  frequency_hz: 5.6953734584452542
  damping: 0.041492672853154743
- speed: 8.3300000000000001
  label: "steer"
  frequency_hz: 10.73038618807391
  damping: 1
- speed: 8.3300000000000001
  label: "wheel hop rear (anti-phase)"
  frequency_hz: 15.240934882456354
  damping: 0.4134467771272306
- speed: 8.3300000000000001
  label: "wheel hop rear (in phase)"
  frequency_hz: 15.353235991319504
  damping: 0.41342272274391356
- speed: 8.3300000000000001
  label: "wheel hop front"
  frequency_hz: 16.702683764431896
  damping: 0.31141928092267318
- speed: 14
  label: "roll"
  frequency_hz: 1.3994829670387474
  damping: 0.26974364215153335
- speed: 14
  label: "bounce"
  frequency_hz: 1.4876611126008217
  damping: 0.20734429159864859
- speed: 14
  label: "roll"
  frequency_hz: 1.8859846778244369
  damping: 0.85568813757410334
- speed: 14
  label: "pitch"
  frequency_hz: 1.9200191300449423
  damping: 0.27128723101051405
- speed: 14
  label: "wobble"
  frequency_hz: 5.898870948117299
  damping: 0.086441788152774604
- speed: 14
  label: "wheel hop rear (anti-phase)"
  frequency_hz: 15.253894346529995
  damping: 0.41439289728795081
- speed: 14
  label: "wheel hop rear (in phase)"
  frequency_hz: 15.353235991319488
  damping: 0.41342272274391351
- speed: 14
  label: "tyre lag front"
  frequency_hz: 16.173812883685706
  damping: 1
- speed: 14
  label: "wheel hop front"
  frequency_hz: 16.702683764431896
  damping: 0.31141928092267379
critical_speeds:
- label: "steer"
  kind: "real to complex"
  speed: 4.1951185913957225
- label: "wobble"
  kind: "stabilising"
  speed: 4.8503784524969857
- label: "steer"
  kind: "complex to real"
  speed: 4.9857275410654545
- label: "yaw/sideslip"
  kind: "real to complex"
  speed: 10.959720088265243
