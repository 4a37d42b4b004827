"""The deck start the stress-control benchmarks share: a packing of
examples/packing/in.packing (N 400 unless -var N), pair lubcontact with a set
of potentials/ness_sun.lubcontact, the affine profile put on and fix deform
shearing at {gdot}; sxy is the shear stress of compute lubcontact/stress.
Fields: repo, dt, set, gdot (literal braces doubled, as str.format wants)."""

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
