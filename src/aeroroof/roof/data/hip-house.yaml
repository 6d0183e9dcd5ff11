# Bundled example: a hip house of 1,200 sq ft (30 ft x 40 ft footprint) under a 6/12 hip
# roof, 1.5 ft overhangs (33 ft x 43 ft seen from above), eaves 3 m up, a 10 ft ridge
# east-west. Four planes: two trapezoids (south, north) and two triangles (east, west), cut
# along the hips; 1586 sq ft of deck. A skylight on the south plane.
# Frames: G is NED with its origin at the first take-off site; each plane's R has its origin at
# the plane's lower-left eave corner, x_R up the slope, y_R along the eave (CONVENTIONS.md).
name: hip-house
high_wind: false
takeoff_sites_G_m:
  - [0.0, 0.0, 0.0]
  - [19.0584, 0.0, 0.0]
planes:
  - id: south
    kind: hip
    pitch: 6/12
    corner_G_m: [5.0, -6.5532, -3.0]
    yaw_deg: 0.0
    outline_R_m: [[0.0, 0.0], [0.0, 13.1064], [5.6228, 8.0772], [5.6228, 5.0292]]
    edges: [eave, hip, ridge, hip]
    obstacles:
      - {id: skylight, kind: skylight, outline_R_m: [[1.5, 6.0], [1.5, 6.6], [2.7, 6.6], [2.7, 6.0]]}
  - id: north
    kind: hip
    pitch: 6/12
    corner_G_m: [15.0584, 6.5532, -3.0]
    yaw_deg: 180.0
    outline_R_m: [[0.0, 0.0], [0.0, 13.1064], [5.6228, 8.0772], [5.6228, 5.0292]]
    edges: [eave, hip, ridge, hip]
  - id: east
    kind: hip
    pitch: 6/12
    corner_G_m: [5.0, 6.5532, -3.0]
    yaw_deg: -90.0        # slopes up to the west
    outline_R_m: [[0.0, 0.0], [0.0, 10.0584], [5.6228, 5.0292]]
    edges: [eave, hip, hip]
  - id: west
    kind: hip
    pitch: 6/12
    corner_G_m: [15.0584, -6.5532, -3.0]
    yaw_deg: 90.0         # slopes up to the east
    outline_R_m: [[0.0, 0.0], [0.0, 10.0584], [5.6228, 5.0292]]
    edges: [eave, hip, hip]
