# A loaded delta auto-rickshaw (one steered front wheel, two rear wheels): the model trike runs
# when no model file is given. Every number is representative of the class (a 145-200 cc
# passenger three-wheeler with a driver and three passengers), not a measurement of a
# particular vehicle; docs/vehicles.md gives the origin of each.
format: trike/1
kind: three_wheeler
name: Loaded delta auto-rickshaw (representative)
speed: 8.33                 # m/s, 30 km/h: the nominal city speed
mass: 680.0                 # kg: 350 kg kerb + 4 x 75 kg + 30 kg luggage
yaw_inertia: 420.0          # kg m^2
roll_inertia: 95.0          # kg m^2: sprung mass about its own CG
pitch_inertia: 380.0        # kg m^2
cg_height: 0.62             # m above ground, laden
roll_arm: 0.52              # m: sprung CG (0.653 m) above the roll axis (0.13 m at the CG: docs/vehicles.md)
roll_damping: 300.0         # N m s/rad: bushes and friction, besides the dampers
wheels:
  - name: front
    x: 1.30                 # m ahead of the CG: 2.0 m wheelbase, 65 % of the load on the rear axle
    y: 0.0
    cornering_stiffness: 14000.0   # N/rad: 4.00-8 tyre at 2.33 kN, 6 per rad per unit load
    camber_stiffness: 700.0        # N/rad
    roll_camber: -1.0              # the fork is on the body: the wheel leans with its roll
    radius: 0.20                   # m: 4.00-8 tyre, loaded
    steered: true
    suspension: {stiffness: 18000.0, damping: 900.0, unsprung_mass: 14.0, tyre_stiffness: 140000.0}
  - name: rear_left
    x: -0.70
    y: 0.575                # m: 1.15 m rear track
    cornering_stiffness: 13000.0   # N/rad: 4.00-8 tyre at 2.17 kN, 6 per rad per unit load
    camber_stiffness: 650.0
    radius: 0.20                   # a rigid axle: no roll camber
    cambered: true
    suspension: {stiffness: 26000.0, damping: 1400.0, unsprung_mass: 18.0, tyre_stiffness: 150000.0}
  - name: rear_right
    x: -0.70
    y: -0.575
    cornering_stiffness: 13000.0
    camber_stiffness: 650.0
    radius: 0.20
    cambered: true
    suspension: {stiffness: 26000.0, damping: 1400.0, unsprung_mass: 18.0, tyre_stiffness: 150000.0}
steering:
  inertia: 0.30             # kg m^2: fork, wheel and drum brake about the steering axis
  damping: 3.0              # N m s/rad: head-bearing friction, linearised
  caster: 0.35              # rad (20 deg)
  trail: 0.070              # m
  pneumatic_trail: 0.02     # m: about a sixth of the 0.12 m contact length
  relaxation_length: 0.15   # m: 1-2 contact lengths of a 4.00-8 tyre
  column_stiffness: 0.0     # N m/rad: 0 = rigid column
  handlebar_inertia: 0.60   # kg m^2: bar (~0.1) plus the driver's hands and forearms (~0.5)
  rider_stiffness: 60.0     # N m/rad: the driver's grip
  rider_damping: 6.0        # N m s/rad
  wheel_spin_inertia: 0.22  # kg m^2: front wheel about its axle
  wheel_radius: 0.21        # m
