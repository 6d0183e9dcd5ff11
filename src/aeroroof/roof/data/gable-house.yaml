# Bundled example: a gable house of 2,000 sq ft (40 ft x 50 ft footprint) under a 6/12 roof,
# 1.5 ft overhangs all round (43 ft x 53 ft of roof seen from above), eaves 3 m up, ridge
# east-west. Two planes of 53 ft x 24.04 ft: 2548 sq ft of deck, about
# 25.5 squares (roofing.md: 80 three-tab shingles a square).
# Frames: G is NED with its origin at the first take-off site; each plane's R has its origin at
# the plane's lower-left eave corner, x_R up the slope, y_R along the eave (CONVENTIONS.md).
name: gable-house
high_wind: false
takeoff_sites_G_m:
  - [0.0, 0.0, 0.0]       # south yard
  - [22.1064, 0.0, 0.0]    # north yard
planes:
  - id: south
    kind: gable
    pitch: 6/12
    corner_G_m: [5.0, -8.0772, -3.0]
    yaw_deg: 0.0          # slopes up to the north, faces south
    outline_R_m: [[0.0, 0.0], [0.0, 16.1544], [7.3267, 16.1544], [7.3267, 0.0]]
    edges: [eave, rake, ridge, rake]
    obstacles:
      - {id: plumbing-vent, kind: vent, outline_R_m: [[2.0, 5.0], [2.0, 5.15], [2.15, 5.15], [2.15, 5.0]]}
  - id: north
    kind: gable
    pitch: 6/12
    corner_G_m: [18.1064, 8.0772, -3.0]
    yaw_deg: 180.0        # slopes up to the south, faces north
    outline_R_m: [[0.0, 0.0], [0.0, 16.1544], [7.3267, 16.1544], [7.3267, 0.0]]
    edges: [eave, rake, ridge, rake]
    obstacles:
      - {id: chimney, kind: chimney, outline_R_m: [[4.5, 3.0], [4.5, 3.9], [5.4, 3.9], [5.4, 3.0]]}
