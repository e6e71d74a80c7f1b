//! One file per `vdyn` subcommand.

pub mod bench;
pub mod eval;
pub mod init;
pub mod maneuver;
pub mod params;
pub mod sim;
pub mod tyre;

/// An error of a subcommand, rendered by `main` as `error: ...`.
pub type CmdError = Box<dyn std::error::Error>;

/// Whether `error` is a write to a closed standard output (`vdyn ... | head`): the reader has
/// what it wanted, so the command ends quietly with success instead of reporting it. Writes to
/// standard output go through a handle (`writeln!`, a CSV or JSON writer), never `println!`,
/// which panics on a closed pipe; their errors arrive here as `io::Error`, or inside a CSV or
/// JSON error.
pub fn is_closed_pipe(error: &(dyn std::error::Error + 'static)) -> bool {
    let mut next = Some(error);
    while let Some(e) = next {
        let kind = if let Some(io) = e.downcast_ref::<std::io::Error>() {
            Some(io.kind())
        } else if let Some(csv) = e.downcast_ref::<csv::Error>() {
            match csv.kind() {
                csv::ErrorKind::Io(io) => Some(io.kind()),
                _ => None,
            }
        } else if let Some(json) = e.downcast_ref::<serde_json::Error>() {
            json.io_error_kind()
        } else {
            None
        };
        if kind == Some(std::io::ErrorKind::BrokenPipe) {
            return true;
        }
        next = e.source();
    }
    false
}
