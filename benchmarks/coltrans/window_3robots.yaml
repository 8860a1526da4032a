plannerType: 'rrtstar'
timelimit: 300.0
numofcables: 3
interpolate: 1000
environment:
  max: [4, 0.6, 1]
  min: [-0.6, -0.6, -0.1]
  obstacles:
    - center: [0.5, 0.4, 0.0]
      size: [0.4, 0.4, 3.0]
      type: box
    - center: [0.5, -0.4, 0.0]
      size: [0.4, 0.4, 3.0]
      type: box
payload:
  start: [-0.5, 0, 0, 0, 0, 0, 1, 1.57, 1.0,  0, 1.0,  4.2, 1.0] # [xi, yi, zi, qwi,qxi,qyi,qzi, az1_i, elv1_i,...azn_i, elvn_i] : initial azimuth(s) and elevation(s)
  goal : [3.5,  0, 0, 0, 0, 0, 1, 1.57, 1.0,  0, 1.0,  4.2, 1.0] # [xi, yi, zi, qwi,qxi,qyi,qzi, az1_i, elv1_i,...azn_i, elvn_i] : initial azimuth(s) and elevation(s)
  shape:
    type: sphere
    size: 0.01 # radius
cables: 
  lengths: [0.5, 0.5, 0.5]
  attachmentpoints: [0., 0., 0., 0., 0., 0., 0., 0., 0.]  #[0.04, 0, 0.005, -0.04, 0.04, 0.005, -0.04, -0.04, 0.005]
  min: [0, 0.6, 0, 0.6, 0, 0.6] # minimum az_i, elv_i for each ith cable 
  max: [6.28, 1.57, 6.28, 1.57, 6.28, 1.57] # maximum az_i, elv_i for each ith cable  
