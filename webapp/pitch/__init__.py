"""The 3D pitch through viser: the field to the rule set's dimensions, robots as batched meshes, behaviours."""
