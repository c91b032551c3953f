# The Müller U0.9 sensitivity study (issue 19): which input moves the profiles, and how
# far, against the validation tier's U0.9 run. `harness study cases|generate|run|report
# cases/muller/studies/sensitivity.yaml` (cases/README.md, "Studies"); each variant is
# the case spec with these overrides, run with the validation tier's protocol.
study: sensitivity
title: Müller U0.9 sensitivity to the uncertain inputs, the mesh, the drag law and the averaging
case: muller
tier: validation
base:
  run: U0.9            # the base keeps the run's id: its folder is the validation tier's U0.9 folder

variants:
  - id: friction0.3
    note: "Coulomb friction 0.1 -> 0.3 for every pair (particle-particle and particle-wall): moist, irregular poppy seeds; 0.1 is the report's guess"
    overrides:
      "contact.pairs[*].friction": 0.3
  - id: restitution0.85
    note: "restitution 0.95 -> 0.85 for every pair; k_n follows from tau_coll and e (report eq. 2), so it changes with ln^2 e too (446.6 -> 447.7 N/m)"
    overrides:
      "contact.pairs[*].restitution": 0.85
  - id: mesh16x64x4
    note: "mesh 32 x 128 x 8 -> 16 x 64 x 4 cells (2.75 x 2.75 x 2.5 mm, dx/d_p 2.3): the coarse grid of a two-mesh grid estimate. The void-fraction box at 16.5 mm (15.125-17.875 mm) has the centres of two coarse cell rows exactly on its edges, so on this mesh it is 5.5 mm tall: those same two rows (13.75-19.25 mm), the coarse grid's cells around 16.5 mm, chosen by geometry instead of round-off (harness refuses the ambiguous box). Every other box and all the velocity boxes (particles, not cells) stay as they are"
    overrides:
      mesh.cells: [16, 64, 4]
      "monitors[0].box_height": 5.5 mm
  - id: drag_beetstra
    note: "drag GidaspowBlended -> Beetstra, van der Hoef & Kuipers (2007)"
    overrides:
      gas.drag_model: Beetstra
  - id: averaging_x2
    note: "the base repeated with twice the averaging time: ten 1 s batches instead of ten 0.5 s ones (end 8 s -> 13 s, the same 3 s start-up); a difference here is the sampling's, not the physics'"
    overrides:
      tiers.validation.end_time: 13 s
      tiers.validation.averaging.batch_length: 1 s

notes:
  - "The case spec holds friction 0.1 and restitution 0.95 for both pairs (types [1, 1] and [1, wall]), the values issue 19 names."
  - "Each run is about 1 h on 2 ranks of a quiet 2-core machine (averaging_x2 about 1.6 h): run them one at a time with `harness study run ... --variant ID --np 2`, with the campaign outside the work tree."
