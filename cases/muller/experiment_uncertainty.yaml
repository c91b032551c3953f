# Experimental uncertainty u_D of the Müller profiles for the ASME V&V 20 budget
# (postproc/validation_budget.py; read by postproc/uncertainty_tables.py). Per quantity:
#
# voxel: each MRI value is an average over a voxel, not a point value. A box average of
#   width h differs from the point value by h^2 S''/24 (validation_budget.box_average_error);
#   S'' is estimated from the digitised profile itself (three-point second differences).
#   Only the width across the bed (x) is used: the voxel's height averages over the
#   vertical profile, which a single elevation does not give, and its depth spans the bed
#   as the simulated monitors do.
#   Source of the widths: the report, ch. 3: "particle velocity was measured with a
#   spatial resolution of 0.94x0.94 mm^2" (Müller et al. 2008); "For volume fraction, the
#   MRI resolution was roughly twice as large, 1.9x2.2 mm^2. It is assumed that the first
#   coordinate corresponds to x as there are 22 data points spread across the width".
#
# digitisation: the files are "digitized from the published figures"
#   (../shared/validation-data/README.md); neither the README nor the upstream repository
#   states the digitisation error. It is estimated from the files: the MRI values sit on a
#   regular voxel pitch across the bed, so the scatter of the digitised x about a straight
#   line in the point index (x_abscissa_from: pitch_scatter) is the digitiser's x error
#   (0.04-0.13 mm for the void fraction files, 0.12-0.37 mm for the velocity ones). The
#   value error is taken as the same share of the figure's value axis as the x error is of
#   its x axis (the bed width, 44 mm); the published figures' value axes are not available
#   to this project, so value_axis_span is assumed, stated here.
#   u_digitisation = sqrt((S' u_x)^2 + u_value^2).
#
# Not in u_D: the MRI's own calibration of signal to solids fraction or velocity (no value
# in the sources available here).
x_axis_span: 0.044            # m, the bed width
quantities:
  void_fraction:
    voxel_width: 1.9e-3        # m
    x_abscissa_from: pitch_scatter
    value_axis_span: 0.6       # assumed (the data span 0.37-0.75)
  particle_vertical_velocity:
    voxel_width: 0.94e-3       # m
    x_abscissa_from: pitch_scatter
    value_axis_span: 0.6       # m/s, assumed (the data span -0.19..0.30 m/s)
