# A quarter of a loaded auto-rickshaw's rear corner: representative values, not measurements
# (docs/vehicles.md). Body 1.3 Hz, wheel hop about 11 Hz.
format: trike/1
kind: quarter_car
name: auto-rickshaw rear quarter (representative)
speed: 8.33
sprung_mass: 180.0        # kg: a third of a 540 kg laden sprung mass
unsprung_mass: 22.0       # kg: wheel, drum brake, half the swing arm
spring_stiffness: 12000.0 # N/m at the wheel
damping: 900.0            # N s/m at the wheel
tyre_stiffness: 150000.0  # N/m: 4.00-8 tyre at 2.8 bar
