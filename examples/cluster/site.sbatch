# Extra #SBATCH lines for `grainwave sweep ... --slurm --sbatch-extra examples/cluster/site.sbatch`:
# a site's account, QoS and constraints. Only #SBATCH lines and comments; grainwave writes
# --array, --output, --chdir and --cpus-per-task itself. Edit for your site.
#SBATCH --account=granular
#SBATCH --qos=normal
#SBATCH --mail-type=END,FAIL
