"""The deck pieces the stress-control benchmarks share (literal braces doubled,
as str.format wants).

SHEARED_PACKING: a packing of examples/packing/in.packing (N 400 unless -var
N), pair lubcontact with a set of potentials/ness_sun.lubcontact, the affine
profile put on and fix deform shearing at {gdot}; sxy is the shear stress of
compute lubcontact/stress.  Fields: repo, dt, set, gdot.
DEVELOPED: that, sheared for a strain of {develop}, then sigma_r = the mean
stress over a strain of {average} (fix avg still defined); ndev and navg are
their steps.
TO_STRESS_CONTROL: fix deform handed to fix lubcontact/shear_stress holding
sigma_r (relaxation time {tau}, from the rate {gdot})."""

SHEARED_PACKING = """
variable N index 400
variable out_packing index none
include {repo}/examples/packing/in.packing
neighbor 0.1 bin
neigh_modify every 1 delay 0 check yes
timestep {dt}
fix move all nve/sphere
pair_style lubcontact
pair_coeff * * {repo}/potentials/ness_sun.lubcontact {set}
compute stress all lubcontact/stress
variable sxy equal c_stress[1][4]
variable half equal 0.5*{gdot}*ly
velocity all ramp vx -${{half}} ${{half}} y $(ylo) $(yhi) units box
fix shear all deform 1 xy erate {gdot} remap v flip yes
"""

DEVELOPED = SHEARED_PACKING + """thermo 100000
variable ndev equal round({develop}/({gdot}*{dt}))
variable navg equal round({average}/({gdot}*{dt}))
run ${{ndev}}
fix avg all ave/time 1 1 1 v_sxy ave running
run ${{navg}}
variable sr equal $(f_avg)
"""

TO_STRESS_CONTROL = """unfix shear
fix ss all lubcontact/shear_stress ${{sr}} tau {tau} rate0 {gdot}
variable tilt equal f_ss[3]
variable hrate equal f_ss[4]
fix shear all deform 1 xy variable v_tilt v_hrate remap v flip yes
"""
