# The IRI reference quarter car ("Golden Car"; Sayers 1986, ASTM E1926): per unit sprung mass
# tyre 653 s^-2, spring 63.3 s^-2, damper 6.0 s^-1, unsprung / sprung mass 0.15. Here with a
# sprung mass of 1 kg, so every parameter is its per-unit value.
format: trike/1
kind: quarter_car
name: IRI Golden Car
speed: 22.22
sprung_mass: 1.0
unsprung_mass: 0.15
spring_stiffness: 63.3
damping: 6.0
tyre_stiffness: 653.0
