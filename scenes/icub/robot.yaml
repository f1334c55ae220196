# The simplified iCub (thesis §4.2, §5.1.2, appendix A.3; docs/BODY.md). Its gaze coordinates are
# learnt by sensorimotor babbling (pschema/body/smc.py learn(), called once by the hook class);
# this spec declares its parameters (a curriculum overrides them in robot.params).
name: icub
description: humanoid reaching in gaze coordinates learnt by babbling; press, grasp, release; stereo
thesis: "§4.2"
hook: pschema.body.icub:ICub
params:
  gaze_step_deg: {default: 8.0, doc: gaze-field grid step (reach fields are centred on it)}
  gaze_az_limits_deg: {default: [-40.0, 24.0], doc: gaze grid pan range (degrees)}
  gaze_el_limits_deg: {default: [-72.0, -32.0], doc: gaze grid tilt range (degrees)}
  depth: {default: false, doc: "stereo-disparity reachability flag on objects (§5.3)"}
  forget_after: {default: 1.0, doc: "short-term memory of unseen objects, sim seconds (§3.2.3)"}
  image_size: {default: [160, 120], doc: per eye (pixels)}
  table_size: {default: [1.2, 1.3], doc: table width (x) and depth (y) in m}
  objects: {default: [blue, red, green], doc: "blocks in the scene (of blue, red, green, orange, purple)"}
  start_poses: {default: {}, doc: "object -> [x, y] on the table at reset; others start off the table"}
  babble_samples: {default: 1500, doc: "SMC arm babbling samples (appendix A.3)"}
  smc_seed: {default: 0, doc: "seed of the SMC babbling: the reach repertoire is the robot's, not the run's"}
  motion_steps: {default: 10, doc: "physics steps per motion (5 ms each, §4.3)"}
