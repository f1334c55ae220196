# The Adept arm (thesis §4.1, §5.1.1, §5.3.1; docs/BODY.md), as data over the generic machinery
# (pschema/body/generic.py): a 10-degree grid over the shoulder j1 and elbow j2, a pointing plane
# (the lift joint raised while the elbow is straight, written j2 = -1, -2 grid steps as in
# Fig. 4.4b), the overhead camera and its visual fields (§4.1.2), a finger that touches.
name: adept
description: planar 2-joint arm on a back-plane, overhead camera, visual fields
thesis: "§4.1"
params:
  grid_step_deg: {default: 10.0, doc: "each joint moves in 10 degree increments (§5.1.1)"}
  j1_limits_deg: {default: [40.0, 140.0], doc: shoulder sweep (degrees)}
  j2_limits_deg: {default: [0.0, 80.0], doc: "elbow (degrees); 0 = straight = the outer limit of the envelope"}
  lift_levels_deg: {default: [10.0, 20.0], doc: "pointing plane: lift for j2 = -1, -2 grid steps (Fig. 4.4b)"}
  workspace_min_y: {default: 0.25, doc: the finger stays this far in front of the back-plane (m)}
  field_radius_px: {default: 10.0, doc: "circular visual fields of 10 px radius (§4.1.2)"}
  object_fields: {default: false, doc: also create a visual field where an object is seen outside all fields}
  field_id_max: {default: 999, doc: "visual field ids are drawn without replacement from 1..max (§5.3.1)"}
  image_size: {default: [320, 240], doc: overhead camera image (pixels)}
  table_size: {default: [1.8, 1.4], doc: "width (x) and depth (y) in m, starting at the back-plane"}
  objects: {default: [blue, red, green], doc: "blocks in the scene (of blue, red, green, orange, purple)"}
  start_poses: {default: {}, doc: "object -> [x, y] on the table at reset; others start off the table"}
  motion_steps: {default: 10, doc: "physics steps per motion (5 ms each, §4.3)"}
actions:
  grid:
    action: move
    joints:
      - {joint: j1, limits_deg: $j1_limits_deg, step_deg: $grid_step_deg}
      - {joint: j2, limits_deg: $j2_limits_deg, step_deg: $grid_step_deg}
    hold_deg: {lift: 0}
  pointing: {joint: lift, levels_deg: $lift_levels_deg, at: j2, at_deg: 0}
  workspace: {min_y: $workspace_min_y}
perception:
  camera: overhead
  image_size: $image_size
  fields: {radius_px: $field_radius_px, id_max: $field_id_max, object_fields: $object_fields}
body:
  # the rendered marker is magenta so a green block stays separable; reported as the thesis's green
  effector: {geom: finger_tip, id: finger, blob: magenta, colour: green}
  touch: {within: 0.006, report: plain}
  base: shoulder
  rest_deg: {j1: -90}  # pointing back behind the back-plane, out of view (§4.1.2)
  min_y: 0.03          # the back-plane
  keep_out: [{x: 0.0, y: 0.0, r: 0.06}]  # the base
  clearance: {xy: 0.0, z: 0.012}
  inside: its base or back-plane
table:
  size: $table_size
  survey: {nudge_mm: 2, nudge_steps: 8}
