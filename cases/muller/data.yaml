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
