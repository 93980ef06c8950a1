//! Slurm job arrays: one array task per shard, then a merge job that waits
//! for all of them (`--dependency=afterok`).

use std::path::{Path, PathBuf};

use crate::error::SweepError;

/// Settings of the generated scripts.
#[derive(Debug, Clone)]
pub struct SlurmOptions {
    /// Number of shards (array tasks).
    pub shards: usize,
    /// CPUs per task (also the `-j` of each shard).
    pub cpus_per_task: usize,
    /// Wall-time limit per task, `HH:MM:SS`.
    pub time: String,
}

fn abs(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| {
        std::env::current_dir()
            .map(|d| d.join(p))
            .unwrap_or_else(|_| p.to_path_buf())
    })
}

/// Write `shards.sbatch`, `merge.sbatch` and `submit.sh` into `dir` for the
/// sweep file `sweep` with final output `output`; returns the submit script.
pub fn write_scripts(
    exe: &Path,
    sweep: &Path,
    output: &Path,
    dir: &Path,
    name: &str,
    o: &SlurmOptions,
) -> Result<PathBuf, SweepError> {
    let io = |p: &Path, e: std::io::Error| SweepError::Io {
        path: p.display().to_string(),
        cause: e,
    };
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let dir = abs(dir);
    let (exe, sweep) = (abs(exe), abs(sweep));
    let output = if output.is_absolute() {
        output.to_path_buf()
    } else {
        std::env::current_dir()
            .map_err(|e| io(output, e))?
            .join(output)
    };
    let n = o.shards;
    let shards = format!(
        "#!/bin/bash\n\
         #SBATCH --job-name=fibernet-{name}\n\
         #SBATCH --array=1-{n}\n\
         #SBATCH --cpus-per-task={c}\n\
         #SBATCH --time={t}\n\
         #SBATCH --output={d}/shard-%a.log\n\
         set -euo pipefail\n\
         # Each task runs one shard; rerunning a task resumes its file.\n\
         {exe} sweep {sweep} --shard ${{SLURM_ARRAY_TASK_ID}}/{n} -j ${{SLURM_CPUS_PER_TASK}} \\\n  -o {d}/shard-${{SLURM_ARRAY_TASK_ID}}.h5\n",
        c = o.cpus_per_task,
        t = o.time,
        d = dir.display(),
        exe = exe.display(),
        sweep = sweep.display(),
    );
    let inputs: Vec<String> = (1..=n)
        .map(|k| format!("{}/shard-{k}.h5", dir.display()))
        .collect();
    let merge = format!(
        "#!/bin/bash\n\
         #SBATCH --job-name=fibernet-{name}-merge\n\
         #SBATCH --cpus-per-task=1\n\
         #SBATCH --time={t}\n\
         #SBATCH --output={d}/merge.log\n\
         set -euo pipefail\n\
         {exe} merge {inputs} -o {out}\n",
        t = o.time,
        d = dir.display(),
        exe = exe.display(),
        inputs = inputs.join(" "),
        out = output.display(),
    );
    let submit = format!(
        "#!/bin/bash\n\
         # Submit the shards as a job array and the merge as a job that waits for all of them.\n\
         set -euo pipefail\n\
         jid=$(sbatch --parsable {d}/shards.sbatch)\n\
         sbatch --dependency=afterok:${{jid%%;*}} {d}/merge.sbatch\n\
         echo \"submitted shards as job $jid; the merge writes {out}\"\n",
        d = dir.display(),
        out = output.display(),
    );
    for (file, text) in [
        ("shards.sbatch", shards),
        ("merge.sbatch", merge),
        ("submit.sh", submit),
    ] {
        let p = dir.join(file);
        std::fs::write(&p, text).map_err(|e| io(&p, e))?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755))
                .map_err(|e| io(&p, e))?;
        }
    }
    Ok(dir.join("submit.sh"))
}
