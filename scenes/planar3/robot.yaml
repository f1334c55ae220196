# planar3: a robot defined only by scene.xml and this spec (docs/ROBOTS.md). Its machinery is
# the Adept's (§4.1: a joint grid, one camera, visual fields learnt from where the effector is
# seen) with the iCub's gripper actions (§5.1.2: press, virtual grasp, release).
name: planar3
description: 3-joint planar arm with a two-finger gripper, overhead camera, visual fields
params:
  grid_step_deg: {default: 20.0, doc: shoulder grid step (degrees)}
  elbow_step_deg: {default: 30.0, doc: elbow grid step (degrees)}
  wrist_step_deg: {default: 60.0, doc: wrist grid step (degrees)}
  field_radius_px: {default: 10.0, doc: "visual field radius in pixels (§4.1.2)"}
  object_fields: {default: false, doc: also create a field where a block is seen outside every field}
  field_id_max: {default: 999, doc: "field ids are drawn without replacement from 1..max (§5.3.1)"}
  image_size: {default: [320, 240], doc: overhead camera image (pixels)}
  table_size: {default: [1.2, 0.9], doc: "table width (x, centred) and depth (y from the base), m"}
actions:
  grid:
    action: move
    joints:
      - {joint: shoulder, param: j1, limits_deg: [20, 160], step_deg: $grid_step_deg}
      - {joint: elbow, param: j2, limits_deg: [-60, 60], step_deg: $elbow_step_deg}
      - {joint: wrist, param: j3, limits_deg: [-60, 60], step_deg: $wrist_step_deg}
  workspace: {min_y: 0.12}
  gripper: {press: true, grasp: virtual, release: true, actuator: grip, closed: -0.012, open: 0.0}
perception:
  camera: overhead
  image_size: $image_size
  fields: {radius_px: $field_radius_px, id_max: $field_id_max, object_fields: $object_fields}
body:
  effector: {geom: grip_tip, id: hand, blob: yellow}
  touch: {within: 0.006, report: object}
  base: base
  rest_deg: {shoulder: -90, elbow: 0, wrist: 0}  # folded back, out of the camera's view
  keep_out: [{x: 0.0, y: 0.0, r: 0.08}]
  min_y: 0.05
table:
  size: $table_size
  survey: {nudge_mm: 2, nudge_steps: 8, far_grid_mm: 40}
