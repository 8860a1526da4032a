cables:
  attachmentpoints: [0., 0, 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.]
  lengths: [0.5, 0.5, 0.5, 0.5]
  max: [6.28, 1.57, 6.28, 1.57, 6.28, 1.57, 6.28, 1.57]
  min: [0, 0, 0, 0, 0, 0, 0, 0]
environment:
  max: [4, 1.0, 1]
  min: [-0.6, -1.0, -0.1]
  obstacles: []
interpolate: 1000
numofcables: 4
payload:
  goal: [1.2, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.1, 1.57, 1.1, 3.14, 1.1, 4.71, 1.1]
  shape:
    size: 0.01
    type: sphere
  start: [-0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.1, 1.57, 1.1, 3.14, 1.1, 4.71, 1.1]
plannerType: rrtstar
timelimit: 300.0
