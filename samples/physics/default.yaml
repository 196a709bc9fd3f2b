# Physics of edgegrasp_sim (MuJoCo 2.2): the defaults, spelled out. These solver settings
# hold force-closed grasps through a 5 s hold; MuJoCo's own defaults (Euler, pyramidal
# cones, impratio 1, condim 3, soft contacts) let most of them slip.
name: default
timestep_s: 0.002
integrator: implicit
cone: elliptic
impratio: 10
noslip_iterations: 10
condim: 4
solref: [0.004, 1.0]
solimp: [0.95, 0.99, 0.001]
# Materials: pads take the gripper profile's friction_coefficient.
object_friction: 0.5
table_friction: 0.5
torsional_friction_m: 0.005
rolling_friction_m: 0.0001
# Household objects: mass = density x volume, clamped to [min, max] unless a scene
# object gives mass_kg.
box_density_kg_m3: 400
cylinder_density_kg_m3: 600
sphere_density_kg_m3: 500
min_mass_kg: 0.1
max_mass_kg: 0.5
# The arm: a stiff Cartesian servo holding the hand's orientation, gravity-compensated.
hand_mass_kg: 1.0
finger_mass_kg: 0.1
arm_stiffness_n_m: 10000
arm_damping_n_s_m: 300
arm_force_limit_n: 100
finger_damping_n_s_m: 400
# Protocol (the paper's): settle, approach, close, lift 10 cm, hold 5 s.
settle_s: 1.0
approach_speed_m_s: 0.1
close_s: 0.8
lift_height_m: 0.10
lift_speed_m_s: 0.1
hold_s: 5.0
success_height_m: 0.08
pushed_m: 0.02
knocked_deg: 45
