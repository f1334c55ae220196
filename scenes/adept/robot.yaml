# The Adept arm (thesis §4.1, §5.1.1, §5.3.1; docs/BODY.md). Its grid, pointing-plane encoding,
# overhead camera and visual fields are implemented by the hook class; this spec declares its
# parameters (defaults mirror the thesis; a curriculum overrides them in robot.params).
name: adept
description: planar 2-joint arm on a back-plane, overhead camera, visual fields
thesis: "§4.1"
hook: pschema.body.adept:Adept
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
