//! `mcint points`: stream a point set to stdout.

use super::CliResult;
use super::args::PointSetArgs;
use mcint::sampler::Sampler;
use std::io::{self, BufWriter, Write};

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum Format {
    Csv,
    Json,
}

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    points: PointSetArgs,
    /// csv: one point per line, comma-separated; json: an array of arrays.
    #[arg(long, value_enum, default_value = "csv")]
    format: Format,
}

/// Coordinates per buffer fill (at least one point): memory stays constant in N and small in d.
const BLOCK: usize = 1 << 14;

pub fn run(args: Args) -> CliResult {
    let sampler = args.points.build()?;
    let out = io::stdout().lock();
    match write_points(&sampler, args.format, out) {
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(()),
        r => Ok(r?),
    }
}

/// Writes every point, each coordinate in Rust's shortest round-trip decimal form.
fn write_points(sampler: &impl Sampler, format: Format, out: impl Write) -> io::Result<()> {
    let mut w = BufWriter::with_capacity(1 << 16, out);
    let (d, n) = (sampler.dim(), sampler.num_points());
    let block = (BLOCK / d).max(1) as u64;
    let mut buf = vec![0.0; d * block as usize];
    let (open, sep, close, row_open, row_close) = match format {
        Format::Csv => ("", "", "", "", "\n"),
        Format::Json => ("[", ",\n", "]\n", "[", "]"),
    };
    w.write_all(open.as_bytes())?;
    let mut start = 0;
    while start < n {
        let m = block.min(n - start);
        let pts = &mut buf[..d * m as usize];
        sampler.fill(start, pts);
        for (k, p) in pts.chunks_exact(d).enumerate() {
            if start + k as u64 > 0 {
                w.write_all(sep.as_bytes())?;
            }
            w.write_all(row_open.as_bytes())?;
            for (j, x) in p.iter().enumerate() {
                if j > 0 {
                    w.write_all(b",")?;
                }
                write!(w, "{x:?}")?;
            }
            w.write_all(row_close.as_bytes())?;
        }
        start += m;
    }
    w.write_all(close.as_bytes())?;
    w.flush()
}
