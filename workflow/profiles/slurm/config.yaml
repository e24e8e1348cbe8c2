# Snakemake settings for a SLURM cluster:
#     snakemake --workflow-profile workflow/profiles/slurm
# Needs the executor plugin in the same environment (the user's install, not a wearlib dependency):
#     pip install snakemake-executor-plugin-slurm
# Each job is submitted with sbatch; the resources below become its --mem (mem_mb), --time (runtime, minutes)
# and --cpus-per-task (threads). Set your account/partition here or on the command line, e.g.
#     snakemake --workflow-profile workflow/profiles/slurm --default-resources slurm_account=myproj
# The values are measured peaks of the default campaign with margin (docs/workflow.md, "Resources").
executor: slurm
jobs: 50                      # at most this many jobs queued or running at once
latency-wait: 60              # seconds to wait for outputs on a shared file system
retries: 1                    # resubmit a job once (e.g. after a node failure)
rerun-incomplete: true
printshellcmds: true

default-resources:
  mem_mb: 2000
  runtime: 20                 # minutes
  # slurm_account: myproject
  # slurm_partition: standard

set-threads:
  simulate: 1                 # the time loop is serial
  wear: 2                     # local wear: numba-parallel over samples
  comparison: 2

set-resources:
  track:
    mem_mb: 1000
    runtime: 10
  profiles:
    mem_mb: 1000
    runtime: 10
  contact_table:
    mem_mb: 1500
    runtime: 10
  simulate:
    mem_mb: 4000
    runtime: 60
  wear:
    mem_mb: 4000
    runtime: 30
  comparison:
    mem_mb: 6000
    runtime: 60
  update:
    mem_mb: 1000
    runtime: 10
  report_iteration:
    mem_mb: 2000
    runtime: 10
  summary:
    mem_mb: 2000
    runtime: 10
