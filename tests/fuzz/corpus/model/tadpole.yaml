# A tadpole trike (two steered front wheels, one rear wheel) with active camber of the front
# wheels: camber follows the lateral acceleration through a 60 ms actuator, so that the tyres'
# camber thrust helps in a turn. Representative values for a 300 kg two-seat leaning-free
# tadpole (docs/vehicles.md); without a steering section the steer angles are inputs.
format: trike/1
kind: three_wheeler
name: Tadpole trike with active camber (representative)
speed: 12.0
mass: 300.0
yaw_inertia: 150.0
roll_inertia: 30.0
cg_height: 0.45
roll_arm: 0.25
roll_stiffness: 9000.0
roll_damping: 400.0
wheels:
  - {name: front_left, x: 0.80, y: 0.60, cornering_stiffness: 9000.0, camber_stiffness: 600.0,
     roll_camber: -0.2, steered: true, cambered: true}
  - {name: front_right, x: 0.80, y: -0.60, cornering_stiffness: 9000.0, camber_stiffness: 600.0,
     roll_camber: -0.2, steered: true, cambered: true}
  - {name: rear, x: -1.20, y: 0.0, cornering_stiffness: 14000.0}
camber_control:
  gain_lateral_acc: 0.02    # rad of camber per m/s^2
  gain_roll: 0.5
  gain_yaw_rate: 0.0
  time_constant: 0.06       # s
