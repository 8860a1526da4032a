cables:
  attachmentpoints: [0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.]
  lengths: [0.5, 0.5, 0.5, 0.5, 0.5]
  max: [6.28, 1.57, 6.28, 1.57, 6.28, 1.57, 6.28, 1.57, 6.28, 1.57]
  min: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
environment:
  max: [4, 0.8, 1]
  min: [-0.6, -0.8, -0.1]
  obstacles:
    - center: [0.5, 0.4, 0.0]
      size: [0.4, 0.4, 3.0]
      type: box
    - center: [0.5, -0.4, 0.0]
      size: [0.4, 0.4, 3.0]
      type: box
interpolate: 1000
numofcables: 5
payload:
  goal: [3.5, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.25, 1.2, 0.0, 1.2, 2.5, 1.2, 3.75, 1.2,
    5.0, 1.2]
  shape:
    size: 0.01
    type: sphere
  start: [-0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.25, 1.2, 0.0, 1.2, 2.5, 1.2, 3.75,
    1.2, 5.0, 1.2]
plannerType: rrtstar
timelimit: 300.0
