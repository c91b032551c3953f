"""Running campaigns: one run (task), many runs locally (local), through Slurm (slurm),
resume (resume), reading solver logs (logwatch) and run folders (run_state)."""
