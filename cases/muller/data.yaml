# Experimental data of the Müller case: where `harness data fetch` gets it, and the
# SHA-256 of every file, so that a changed upstream file (or a corrupt download) is an
# error and nothing is written. The data files themselves are never in this repository.
#
# Upstream: Müller et al. 2008 (MRI particle velocity, U = 0.9 m/s) and 2009 (MRI void
# fraction, U = 0.6 and 0.9 m/s), digitised from the published figures and kept in the
# public repository xiaoh/sediFoam. Each upstream file is a two-column text table (x in m,
# value; tab or space separated, no header); the harness writes it as CSV with the header
# line of `columns` (contracts/RESULTS.md).
source:
  name: "xiaoh/sediFoam (Müller et al. 2008, 2009)"
  commit: e6651191e6f0fb10a71cd86af1ef2dac1ed9ecb5
  base_url: https://raw.githubusercontent.com/xiaoh/sediFoam/e6651191e6f0fb10a71cd86af1ef2dac1ed9ecb5/
files:
  - file: U0.9_velocity_y15mm.csv
    columns: [x_m, v_p_mean_m_per_s]
    upstream: cases/auto-testing/test-cases/expMueller09/data/experimentData/Uy1.dat
    upstream_sha256: f5d4a964d1f408b0270399f5e5b55980b634a6604214c2e5ad4c8f060760cbc8
    sha256: 97f3765d820c85592a1860dc735f4e9735f887feaa94bbc557d7b1d3911209b7
  - file: U0.9_velocity_y25mm.csv
    columns: [x_m, v_p_mean_m_per_s]
    upstream: cases/auto-testing/test-cases/expMueller09/data/experimentData/Uy2.dat
    upstream_sha256: 7ed7a02b3b57a9db3afc8ca6d80e7e94e335c3a78fb912e1056904e71d005247
    sha256: e626be1600c140e0577bfa8aeb48e7fde51d8bf5346f5354fe7f07edc57e0f3c
  - file: U0.9_velocity_y35mm.csv
    columns: [x_m, v_p_mean_m_per_s]
    upstream: cases/auto-testing/test-cases/expMueller09/data/experimentData/Uy3.dat
    upstream_sha256: ae0a57c0d6d0e129741a2010b81ebea9e6c430cb513660fddf102fbfffc22107
    sha256: ebf11d3da61ea9ad2f30e2017029873faa1d471e1111480cf832628f47a1302b
  - file: U0.9_voidfraction_y16.4mm.csv
    columns: [x_m, void_fraction]
    upstream: cases/auto-testing/test-cases/expMueller09/data/experimentData/concentration1.dat
    upstream_sha256: 4dc1766426327bf60e17df484bb02c64225522dfe5735506b63067240dededc8
    sha256: 074e0b287c8cf327df413f229cfbc94664d2edd6d8df352aefea11127d917dd0
  - file: U0.9_voidfraction_y31.2mm.csv
    columns: [x_m, void_fraction]
    upstream: cases/auto-testing/test-cases/expMueller09/data/experimentData/concentration2.dat
    upstream_sha256: 7340f93e5683da950d95f761a2517f984de95d24082e301de8facd24e7c60cab
    sha256: cb2eb3232562320e5b98829927351906b25b4fc2f6c14ac3b17a8c3566b415fa
  - file: U0.6_voidfraction_y16.4mm.csv
    columns: [x_m, void_fraction]
    upstream: cases/auto-testing/test-cases/expMueller06/data/experimentData/concentration1.dat
    upstream_sha256: 276c73c8dff6c9083d22ca35b4ed4a4496f14f51636a49968081d407d381010f
    sha256: 78e2ecd4af351f579f6938e225e336d99364e8fc4b3a32e9d19c8575a9565bf6
  - file: U0.6_voidfraction_y31.2mm.csv
    columns: [x_m, void_fraction]
    upstream: cases/auto-testing/test-cases/expMueller06/data/experimentData/concentration2.dat
    upstream_sha256: 6d51725205a8afdd58d93b1894f97d2f110e7655055a95a32d8c85ad64a87591
    sha256: c0ac6bf606d1e9aa135213e51e62e1844ae6120101ff7b38aef405f1b517da50
  # A second code, not data: sediFoam's own CFD-DEM results of this bed (OpenFOAM + LAMMPS,
  # time-averaged profiles, data/sets_bench/ beside the experimental files at the same
  # commit; its auto-testing plots them as "previous simulation"). The report draws them
  # as a second simulation, never as data (postproc/second_code.py compares both codes
  # with the MRI on 4-40 mm). Columns as sediFoam's sampling writes them: alphaMean is the
  # mean PARTICLE volume fraction (void fraction = 1 - value); UaMean the mean particle
  # velocity Ux Uy Uz (y vertical). Sampling lines (system/sampleDict): x 1-43 mm at
  # z = 5 mm; lineY1/Y2 at y = 16.4/31.2 mm, lineY3/4/5 at 15/25/35 mm (expMueller09).
  # expMueller06's velocity lines are not registered: U0.6 has no MRI velocity, and the
  # validation-data README puts its lineY3 at 19.9 mm, not the elevation of sampleDict.
  # Hashes of the byte copies of the upstream files kept in the validation-data folder
  # (upstream/sediFoam/, same paths), the same copies the experimental entries were taken from.
  - file: sediFoam/U0.9_particle_fraction_y16.4mm.csv
    kind: second_code
    code: sediFoam
    columns: [x_m, particle_volume_fraction]
    upstream: cases/auto-testing/test-cases/expMueller09/data/sets_bench/lineY1_alphaMean.xy
    upstream_sha256: ff5bf4ff282d05139ad5f91f949e8871e4a6724b1931927986f2790a02c0a982
    sha256: 5af6cb120aff05583167e562a0724de326b2391f4e5fd4fa5172a99c8fc9dd7c
  - file: sediFoam/U0.9_particle_fraction_y31.2mm.csv
    kind: second_code
    code: sediFoam
    columns: [x_m, particle_volume_fraction]
    upstream: cases/auto-testing/test-cases/expMueller09/data/sets_bench/lineY2_alphaMean.xy
    upstream_sha256: 14e95c93b94b0f0bfbf5db916d4c76a31dea0e246b64da5b4ad226242f9833bf
    sha256: a0cf5e7726023647de64ed691cfb733a2acffa46bd918c4d98d7d2f6c5ddf718
  - file: sediFoam/U0.9_particle_velocity_y15mm.csv
    kind: second_code
    code: sediFoam
    columns: [x_m, Ux_m_per_s, Uy_m_per_s, Uz_m_per_s]
    upstream: cases/auto-testing/test-cases/expMueller09/data/sets_bench/lineY3_UaMean.xy
    upstream_sha256: f39e167c25e0f55d5e22556d20a018bd01d02adebc2cb973840d52f48abcc69a
    sha256: ce763e6f674c498bcec3637a391898d4c01e193cd23930f5342dfa2b9539f0ea
  - file: sediFoam/U0.9_particle_velocity_y25mm.csv
    kind: second_code
    code: sediFoam
    columns: [x_m, Ux_m_per_s, Uy_m_per_s, Uz_m_per_s]
    upstream: cases/auto-testing/test-cases/expMueller09/data/sets_bench/lineY4_UaMean.xy
    upstream_sha256: 651aa7425fdfcaf5aed96075a0b29b15d0246b4aae82162c0d6db44df2b18bb0
    sha256: b19f386df47aaa0fb9acadf3072faa059f6d21a9b7d94444fca1771ccb87ac7f
  - file: sediFoam/U0.9_particle_velocity_y35mm.csv
    kind: second_code
    code: sediFoam
    columns: [x_m, Ux_m_per_s, Uy_m_per_s, Uz_m_per_s]
    upstream: cases/auto-testing/test-cases/expMueller09/data/sets_bench/lineY5_UaMean.xy
    upstream_sha256: eb263ca0df849b277edac5be72fd9f0bda54711a005ab8e0c6d481d16dce6413
    sha256: 648d6f69aea6b84aac86a97b0d350f24dcbccfc82bdd8165ed1cafda38eba985
  - file: sediFoam/U0.6_particle_fraction_y16.4mm.csv
    kind: second_code
    code: sediFoam
    columns: [x_m, particle_volume_fraction]
    upstream: cases/auto-testing/test-cases/expMueller06/data/sets_bench/lineY1_alphaMean.xy
    upstream_sha256: ef4c5e4c00851b1486990a055fc1b746eaa04d316e93cac079a1fe80d551c328
    sha256: e6bff1c2691c621d848dd45c8c3b93d0c16729070b6ff16d2d28942252ee9ef7
  - file: sediFoam/U0.6_particle_fraction_y31.2mm.csv
    kind: second_code
    code: sediFoam
    columns: [x_m, particle_volume_fraction]
    upstream: cases/auto-testing/test-cases/expMueller06/data/sets_bench/lineY2_alphaMean.xy
    upstream_sha256: 4c73611497766eaa2dafb9cf64d3585a4e9d063342de7694f8465cb6d599ab7f
    sha256: 4b9de9b5039f39b52d5891fbe54da7f11ed68140e65e9912b33a3ccc0ad1ee5f
