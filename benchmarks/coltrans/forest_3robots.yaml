plannerType: 'rrtstar'
timelimit: 300.0
numofcables: 3
interpolate: 1000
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

payload: 
  start: [0.0,  -1.0, 0, 0, 0, 0, 1, 1.57, 1.0,  0, 1.0,  4.2, 1.0] # [xi, yi, zi, qwi,qxi,qyi,qzi, az1_i, elv1_i,...azn_i, elvn_i] : initial azimuth(s) and elevation(s)
  goal : [0.0,  2.0, 0, 0, 0, 0, 1, 1.57, 1.0,  0, 1.0,  4.2, 1.0] # [xi, yi, zi, qwi,qxi,qyi,qzi, az1_i, elv1_i,...azn_i, elvn_i] : initial azimuth(s) and elevation(s)
  shape:
    type: sphere
    size: 0.01 # radius
cables: 
  lengths: [0.5, 0.5, 0.5]
  attachmentpoints: [0., 0., 0., 0., 0., 0., 0., 0., 0.]  #[0.04, 0, 0.005, -0.04, 0.04, 0.005, -0.04, -0.04, 0.005]
  min: [0, 0.0, 0, 0.0, 0, 0.0] # minimum az_i, elv_i for each ith cable 
  max: [6.28, 1.57, 6.28, 1.57, 6.28, 1.57] # maximum az_i, elv_i for each ith cable  
