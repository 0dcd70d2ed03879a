# The object catalogue. Sizes are full extents in metres (x, y, z); for a cylinder x = y = diameter.
# `grip` is where the hand holds the object, in its own frame, measured from its centre: a pivot
# like Unity's in AI2-Thor. Samplers never read it; the simulator does.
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
