# The object catalogue. Sizes are full extents in metres (x, y, z); for a cylinder x = y = diameter.
# `grip` is the object's pivot: where the hand holds it, in its own frame, measured from its box
# centre, like a Unity pivot in AI2-Thor (perception reports the pivot's position, as AI2-Thor's
# metadata does; the hand-designed sampler ignores it).
# Mesh objects come from the pybullet wheel (`mesh` is relative to pybullet_data). Their `size` is
# the bounding box after `scale` (per axis, on the file's units) and `upright` (roll, pitch, yaw
# in radians, so that z is up); written here (so loading the catalogue reads no mesh file) and
# checked against the file by tests/sim/test_meshes.py. Their
# centre of mass and inertia are the mesh's own, for the given mass (uniform density over the
# collision hulls). Masses and materials are household ones; `behaviour` says what each tends to
# do when dropped (tests check the rollers roll and the topplers topple). `size_class` (small <
# 12 cm < medium < 25 cm < large, by the largest extent) is for scene generators.
objects:
  cube:          # small, centre-gripped: the hand-designed sampler's best case
    size: [0.10, 0.10, 0.10]
    mass: 0.2
    friction: 0.6
    grip: [0.0, 0.0, 0.0]
    color: [0.85, 0.25, 0.2, 1.0]
  plank:         # long and thin, gripped near one end
    size: [0.40, 0.08, 0.04]
    mass: 0.3
    friction: 0.5
    grip: [-0.17, 0.0, 0.0]
    color: [0.75, 0.6, 0.35, 1.0]
  slab:          # wide and flat, gripped near a corner
    size: [0.30, 0.30, 0.03]
    mass: 0.4
    friction: 0.5
    grip: [-0.12, -0.12, 0.0]
    color: [0.4, 0.55, 0.8, 1.0]
  tallbox:       # aspect ratio about 4: topples when dropped carelessly
    size: [0.08, 0.08, 0.32]
    mass: 0.25
    friction: 0.5
    grip: [0.0, 0.0, 0.12]
    color: [0.3, 0.7, 0.4, 1.0]
  can:           # a cylinder: rolls unless rolling and spinning friction hold it
    shape: cylinder
    size: [0.10, 0.10, 0.14]
    mass: 0.2
    friction: 0.4
    grip: [0.0, 0.0, 0.0]
    color: [0.8, 0.8, 0.85, 1.0]
  rubberblock:   # bouncy
    size: [0.12, 0.12, 0.08]
    mass: 0.15
    friction: 0.9
    restitution: 0.6
    grip: [0.0, 0.04, 0.0]
    color: [0.9, 0.5, 0.7, 1.0]
  icebox:        # slippery, gripped off-centre along x
    size: [0.16, 0.10, 0.10]
    mass: 0.3
    friction: 0.08
    grip: [-0.06, 0.0, 0.0]
    color: [0.6, 0.9, 0.95, 1.0]
  brick:         # heavy
    size: [0.20, 0.10, 0.06]
    mass: 2.0
    friction: 0.7
    grip: [0.0, 0.0, 0.0]
    color: [0.65, 0.2, 0.15, 1.0]
  crate:         # big enough to stand on and to block a gap; gripped near its top
    size: [0.30, 0.30, 0.25]
    mass: 1.5
    friction: 0.7
    grip: [0.0, 0.0, 0.08]
    color: [0.55, 0.4, 0.2, 1.0]

  # ---- meshes from pybullet_data: landings a box model cannot predict ----
  duck:          # rubber duck, 9.9 x 7.0 x 9.3 cm; held by its head; light and bouncy
    shape: mesh
    mesh: duck_vhacd.obj
    size: [0.0993, 0.0696, 0.0928]  # the file's bounding box after scale and upright
    visual_mesh: duck.obj
    scale: [0.06, 0.06, 0.06]
    upright: [1.5708, 0.0, 0.0]
    mass: 0.06
    friction: 0.8
    restitution: 0.5
    grip: [0.0, 0.0, 0.03]
    color: [1.0, 0.85, 0.1, 1.0]
    behaviour: [bounces, topples]
  teddy:         # teddy bear, 22.8 x 18.8 x 28 cm; held by its head, centre of mass low; soft
    shape: mesh
    mesh: teddy2_VHACD_CHs.obj
    size: [0.2282, 0.1882, 0.2796]  # the file's bounding box after scale and upright
    scale: [0.3, 0.3, 0.3]
    upright: [1.5708, 0.0, 0.0]
    mass: 0.3
    friction: 1.0
    restitution: 0.0
    rolling_friction: 0.01
    spinning_friction: 0.01
    grip: [0.0, 0.0, 0.11]
    color: [0.6, 0.4, 0.25, 1.0]
    behaviour: [topples, off-centre]
  soccerball:    # a size-5 football: 22 cm, 0.43 kg; FIFA's bounce test (2 m drop, 1.2-1.65 m
    shape: mesh  # rebound) means restitution 0.8; low rolling friction on a hard floor
    mesh: soccerball.obj
    collision: sphere  # exact for a ball (its mesh's hull is a faceted sphere) and ~10x cheaper a bounce
    size: [0.2202, 0.2203, 0.2216]  # the file's bounding box after scale and upright
    scale: [0.22, 0.22, 0.22]
    mass: 0.43
    friction: 0.6
    restitution: 0.8
    rolling_friction: 0.001
    spinning_friction: 0.001
    grip: [0.0, 0.0, 0.0]
    color: [0.95, 0.95, 0.95, 1.0]
    behaviour: [rolls, bounces]
  mug:           # ceramic mug, 8.2 x 12.2 x 10 cm with its handle; held by the handle
    shape: mesh
    mesh: objects/mug_col.obj
    size: [0.0820, 0.1216, 0.1000]  # the file's bounding box after scale and upright
    visual_mesh: objects/mug.obj
    mass: 0.35
    friction: 0.5
    restitution: 0.1
    grip: [0.0, 0.045, 0.0]
    color: [0.9, 0.9, 0.8, 1.0]
    behaviour: [topples, off-centre]
  jenga:         # a large wooden jenga block stood on end, 3 x 5 x 15 cm; held near its top
    shape: mesh
    mesh: jenga/jenga.obj
    size: [0.0300, 0.0500, 0.1500]  # the file's bounding box after scale and upright
    scale: [0.03, 0.05, 0.15]
    mass: 0.12
    friction: 0.4
    restitution: 0.2
    grip: [0.0, 0.0, 0.06]
    color: [0.85, 0.7, 0.45, 1.0]
    behaviour: [topples, slides]
  lego:          # a toy building brick, 6.4 x 6.4 x 4.6 cm (ABS); studs up
    shape: mesh
    mesh: lego/lego_vhacd.obj
    size: [0.0639, 0.0639, 0.0463]  # the file's bounding box after scale and upright
    visual_mesh: lego/lego.obj
    scale: [0.2, 0.2, 0.2]
    upright: [1.5708, 0.0, 0.0]
    mass: 0.03
    friction: 0.35
    restitution: 0.4
    grip: [0.0, 0.0, 0.02]
    color: [0.85, 0.1, 0.1, 1.0]
    behaviour: [bounces, slides]
  domino:        # a standing domino tile, 5.1 x 1.3 x 10.2 cm; held at its top edge
    shape: mesh
    mesh: domino/domino.obj
    size: [0.0508, 0.0127, 0.1016]  # the file's bounding box after scale and upright
    scale: [2.0, 2.0, 2.0]
    mass: 0.035
    friction: 0.3
    restitution: 0.2
    grip: [0.0, 0.0, 0.045]
    color: [0.1, 0.1, 0.1, 1.0]
    behaviour: [topples]
  bunny:         # a ceramic bunny figurine (the Stanford bunny), 9.3 x 19.7 x 14.4 cm; held by its back
    shape: mesh
    mesh: bunny.obj
    size: [0.0926, 0.1975, 0.1443]  # the file's bounding box after scale and upright
    scale: [0.1, 0.1, 0.1]
    upright: [1.5708, 0.0, 0.0]
    mass: 0.4
    friction: 0.5
    restitution: 0.1
    grip: [0.0, 0.04, 0.05]
    color: [0.8, 0.75, 0.7, 1.0]
    behaviour: [topples, off-centre]
  random_000:    # pybullet's random_urdfs/000 at its URDF's scale: 9 x 12 x 3.2 cm, 600 kg/m^3
    shape: mesh
    mesh: random_urdfs/000/000.obj
    size: [0.0904, 0.1202, 0.0316]  # the file's bounding box after scale and upright
    scale: [0.015, 0.015, 0.015]
    mass: 0.053
    friction: 0.5
    restitution: 0.1
    color: [0.5, 0.7, 0.3, 1.0]
    behaviour: [slides]

furniture:       # static (mass 0)
  sofa:
    size: [1.8, 0.8, 0.8]
    color: [0.35, 0.35, 0.5, 1.0]
  armchair:
    size: [0.8, 0.8, 0.8]
    color: [0.45, 0.3, 0.35, 1.0]
  table:
    size: [1.2, 0.7, 0.45]
    color: [0.5, 0.38, 0.25, 1.0]
  shelf:
    size: [1.0, 0.4, 1.2]
    color: [0.4, 0.3, 0.2, 1.0]
  bench:         # low: a held object passes over it, the agent does not
    size: [1.0, 0.4, 0.45]
    color: [0.5, 0.42, 0.3, 1.0]

cabinets:        # static furniture with a hinged door (tasks 4 and 5); the front faces the cabinet's +x
  cabinet:       # opaque door: what is inside is not perceived while it is closed
    size: [0.45, 0.55, 0.6]
    color: [0.5, 0.4, 0.3, 1.0]
    door_color: [0.7, 0.45, 0.25, 1.0]
  glasscabinet:  # glass door: its contents are seen, but reached only with the door open
    size: [0.45, 0.55, 0.6]
    transparent: true
    color: [0.5, 0.4, 0.3, 1.0]
    door_color: [0.6, 0.8, 0.9, 0.5]
