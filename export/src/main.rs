//! `cargo run --release -p export`: build the cdylib (portable: cargo-zigbuild against glibc 2.17 when
//! available) and pack every FMU and `SeatSuspension.ssp` into `dist/`.
//! `--update-model-descriptions` instead rewrites the reviewed copies in `modelDescription/` (a test
//! fails while they differ from the code). The packer only packs: the inverse damper models come from
//! `models/` (the `train` binary of `damper-inverse` trains them; a missing one is trained here with
//! the default budget), the controller is tuned by `tune` of the native master.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Parser;

mod crosscheck;
mod resources;

#[derive(Parser)]
#[command(about = "Build and pack the mr-seat-fmu FMUs")]
struct Cli {
    /// Output folder of the FMUs.
    #[arg(long, default_value = "dist")]
    out: PathBuf,
    /// Pack this linux64 cdylib as given instead of building one (e.g. a debug build for valgrind).
    #[arg(long)]
    library: Option<PathBuf>,
    /// Also pack the binaries of other platforms built elsewhere: DIR/<platform>/<library>
    /// (win64/*.dll, darwin64/*.dylib, …) becomes binaries/<platform>/<modelIdentifier>.<ext>.
    #[arg(long)]
    binaries: Option<PathBuf>,
    /// Folder of the trained inverse models packed as resources; missing ones are trained there
    /// with the default (CI-sized) budget first.
    #[arg(long, default_value = "models")]
    models: PathBuf,
    /// Only rewrite `modelDescription/*.xml` from the code (after reviewing the difference).
    #[arg(long)]
    update_model_descriptions: bool,
}

fn absolute(p: PathBuf) -> PathBuf {
    if p.is_absolute() {
        p
    } else {
        export::workspace_root().join(p)
    }
}

/// Rewrites `modelDescription/<id>.xml` and the variable tables of the README (each the table
/// that follows the heading `## <id> variables`) from the code.
fn update_model_descriptions() -> Result<()> {
    let root = export::workspace_root();
    let readme_path = root.join("README.md");
    let mut readme = std::fs::read_to_string(&readme_path).context("reading README.md")?;
    for entry in &mr_seat_fmu::MODELS {
        let info = (entry.info)();
        let md = root
            .join("modelDescription")
            .join(format!("{}.xml", info.identifier));
        std::fs::write(&md, export::model_description(info))
            .with_context(|| format!("writing {}", md.display()))?;
        println!("wrote {}", md.display());
        readme = replace_table(
            &readme,
            info.identifier,
            &fmi2_slave::docs::variables_markdown(info),
        )?;
    }
    std::fs::write(&readme_path, readme).context("writing README.md")?;
    println!("wrote {}", readme_path.display());
    Ok(())
}

/// `readme` with the table after `## <id> variables` replaced by `table`.
fn replace_table(readme: &str, id: &str, table: &str) -> Result<String> {
    let heading = format!("## {id} variables\n");
    let at = readme
        .find(&heading)
        .with_context(|| format!("README.md has no heading '## {id} variables'"))?;
    let start = at
        + readme[at..]
            .find("\n| name |")
            .with_context(|| format!("README.md: no variable table under '## {id} variables'"))?
        + 1;
    let len = readme[start..]
        .split_inclusive('\n')
        .take_while(|l| l.starts_with('|'))
        .map(str::len)
        .sum::<usize>();
    Ok(format!(
        "{}{table}{}",
        &readme[..start],
        &readme[start + len..]
    ))
}

fn pack(cli: Cli) -> Result<()> {
    let root = export::workspace_root();
    let lib_path = match cli.library {
        Some(p) => {
            println!("linux64 binary: {} (as given)", p.display());
            p
        }
        None => {
            let built = export::portable::build(&root)?;
            println!("linux64 binary: {} ({})", built.path.display(), built.how);
            built.path
        }
    };
    let library =
        std::fs::read(&lib_path).with_context(|| format!("reading {}", lib_path.display()))?;
    let others = match &cli.binaries {
        Some(dir) => export::platforms::read(dir)?,
        None => Vec::new(),
    };
    for b in &others {
        println!(
            "{} binary from {}",
            b.platform,
            cli.binaries.as_ref().unwrap().display()
        );
    }
    let mut packed = Vec::new();
    let out = absolute(cli.out);
    let models = absolute(cli.models);
    for entry in &mr_seat_fmu::MODELS {
        let info = (entry.info)();
        let fmu = out.join(format!("{}.fmu", info.identifier));
        let mut resources = resources::resources(info.resources, &models)?;
        resources.extend(
            mr_seat_fmu::generated_resources(info.identifier)
                .into_iter()
                .map(|(path, bytes)| export::Entry {
                    path: path.to_owned(),
                    bytes,
                }),
        );
        let mut files = export::entries(info, &library, resources);
        files.extend(export::platforms::entries(info.identifier, &others));
        export::write_fmu(&fmu, &files)?;
        packed.push(export::Entry {
            path: format!("{}.fmu", info.identifier),
            bytes: std::fs::read(&fmu)?,
        });
        crosscheck::write(info, &fmu, &out.join("crosscheck"))?;
        println!("wrote {} ({})", fmu.display(), fmi2_slave::guid::of(info));
    }
    let infos: Vec<_> = mr_seat_fmu::MODELS.iter().map(|e| (e.info)()).collect();
    let ssp = out.join("SeatSuspension.ssp");
    export::write_fmu(
        &ssp,
        &export::ssp::entries(&infos, packed, export::TOOL_VERSION)?,
    )?;
    println!("wrote {}", ssp.display());
    Ok(())
}

fn main() -> Result<()> {
    let cli = Cli::parse();
    if cli.update_model_descriptions {
        update_model_descriptions()
    } else {
        pack(cli)
    }
}
