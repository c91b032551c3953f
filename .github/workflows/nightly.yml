# The nightly regression on a self-hosted runner (GitHub Actions).
#
# Why GitHub Actions rather than GitLab CI schedules: the schedule is the `cron:` line
# below, in the repository, reviewed and versioned with the code it tests; GitLab keeps
# pipeline schedules in the project's settings, outside the repository. Both run the
# same `make nightly`; nothing here is specific to the forge beyond this file.
#
# The runner is a machine set up once with `make setup` prerequisites (Debian 12, root
# for apt or the packages already installed) and the labels below. NIGHTLY_ROOT is a
# folder on the runner that survives between jobs, so every night's campaign and the
# history index (history.jsonl) accumulate there; the job also uploads the night's
# report. The job's status is the regression verdict (make nightly's exit status).
name: nightly

on:
  schedule:
    - cron: "0 1 * * *"   # 01:00 UTC every night
  workflow_dispatch: {}

concurrency:
  group: nightly
  cancel-in-progress: false

jobs:
  nightly:
    runs-on: [self-hosted, linux, x64, cfddem]
    timeout-minutes: 360
    env:
      NIGHTLY_ROOT: /var/lib/cfddem/nightly
      HARNESS_DATA_DIR: /var/lib/cfddem/validation-data
    steps:
      - uses: actions/checkout@v4
      - name: make setup (idempotent; seconds when nothing changed)
        run: make setup
      - name: make nightly (campaign, verify, compare, report, history line)
        run: make nightly
      - name: history of the last nights
        if: always()
        run: .venv/bin/harness history --root "$NIGHTLY_ROOT" --last 30
      - name: upload the report
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: nightly-report
          path: report/out/
          if-no-files-found: warn
