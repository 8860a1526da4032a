cables:
  attachmentpoints: [0,0,0, 0,0,0, 0,0,0, 0,0,0, 0,0,0, 0,0,0]
  lengths: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
  max: [6.28, 1.57, 6.28, 1.57, 6.28, 1.57, 6.28, 1.57, 6.28, 1.57, 6.28, 1.57]
  min: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
environment:
  max: [0.76,   2.1,  0.5]
  min: [-0.76, -1.1,  0.0]
  obstacles:
    - center: [0.75, -0.25, 0] #0
      size: [0.1, 0.1, 3.0]
      type: box
    - center: [-0.2, -0.25, 0] #1
      size: [0.1, 0.1, 3.0]
      type: box
    - center: [-0.75, -0.25, 0] #2
      size: [0.1, 0.1, 3.0]
      type: box
    - center: [0.7, 0.5, 0] #3
      size: [0.1, 0.1, 3.0]
      type: box
    - center: [0.3, 0.25, 0] #4
      size: [0.1, 0.1, 3.0]
      type: box
    - center: [-0.6, 0.5, 0] #5
      size: [0.1, 0.1, 3.0]
      type: box
    - center: [0.5, 1.25, 0] #6
      size: [0.1, 0.1, 3.0]
      type: box
    - center: [-0.1, 1.0, 0] #7
      size: [0.1, 0.1, 3.0]
      type: box
    - center: [-0.5, 1.0, 0] #8
      size: [0.1, 0.1, 3.0]
      type: box

interpolate: 1000
numofcables: 6
payload:
  goal: [0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.04, 1.1, 0.0, 1.1, 2.08, 1.1, 3.16,
    1.1, 4.2, 1.1, 5.24, 1.1]
  shape:
    size: 0.01
    type: sphere
  start: [0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.04, 1.1, 0.0, 1.1, 2.08, 1.1, 3.16,
    1.1, 4.2, 1.1, 5.24, 1.1]
plannerType: rrtstar
timelimit: 300.0
