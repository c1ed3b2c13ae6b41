//! `rill run --snapshots DIR --every S`: the particles at regular times, for
//! post-processing. Each snapshot is written twice, as VTK XML PolyData
//! (`snapshot_NNNNN.vtp`, which ParaView opens; points with velocity,
//! density, pressure and id, and the time as the `TimeValue` field) and as
//! CSV (`snapshot_NNNNN.csv`); `snapshots.pvd` lists them with their
//! times, so ParaView reads the directory as one time series. The first is
//! the initial state, t = 0.

use crate::CliError;
use rill::World;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Most snapshots one run may write (each is one .vtp and one .csv).
pub const MAX_SNAPSHOTS: u64 = 10_000;

/// The CSV columns of a snapshot, with units.
pub const CSV_HEADER: &str = "id,x_m,y_m,vx_m_per_s,vy_m_per_s,density_kg_per_m3,pressure_pa";

/// Snapshots due every `every` frames, into `dir`.
pub struct Snapshots {
    dir: PathBuf,
    every: u64,
    written: Vec<(f64, String)>,
}

impl Snapshots {
    /// Checks `every_s` (simulated seconds between snapshots, at least
    /// one frame of `frame_dt` s) against a run of `frames` frames and
    /// creates `dir`. Snapshots fall on whole frames: every
    /// round(every_s / frame_dt) of them.
    pub fn new(
        dir: &Path,
        every_s: f64,
        frame_dt: f64,
        frames: u64,
    ) -> Result<Snapshots, CliError> {
        if !every_s.is_finite() || every_s < frame_dt * (1.0 - 1e-6) {
            return Err(CliError::bad_input(format!(
                "--every: {every_s} s is not a number of seconds of at least one frame ({frame_dt} s)"
            )));
        }
        let every = (every_s / frame_dt).round().max(1.0) as u64;
        let count = frames / every + 1;
        if count > MAX_SNAPSHOTS {
            return Err(CliError::bad_input(format!(
                "--every: {every_s} s over {frames} frames of {frame_dt} s makes {count} snapshots, more than {MAX_SNAPSHOTS}: take them less often"
            )));
        }
        std::fs::create_dir_all(dir).map_err(|e| {
            CliError::io(format!("--snapshots: cannot create {}: {e}", dir.display()))
        })?;
        Ok(Snapshots {
            dir: dir.to_path_buf(),
            every,
            written: Vec::new(),
        })
    }

    /// Is a snapshot due after `frame` frames (0: the initial state)?
    pub fn due(&self, frame: u64) -> bool {
        frame % self.every == 0
    }

    /// Writes the world's particles now, and the collection listing every
    /// snapshot so far (replaced whole, so a stopped run leaves a valid one).
    pub fn write(&mut self, w: &World) -> Result<(), CliError> {
        let name = format!("snapshot_{:05}", self.written.len());
        let (vtp, csv) = (vtp(w), csv(w));
        self.put(&format!("{name}.vtp"), &vtp)?;
        self.put(&format!("{name}.csv"), &csv)?;
        self.written.push((w.time(), format!("{name}.vtp")));
        let mut pvd = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (t, file) in &self.written {
            let _ = writeln!(
                pvd,
                "    <DataSet timestep=\"{t}\" part=\"0\" file=\"{file}\"/>"
            );
        }
        pvd.push_str("  </Collection>\n</VTKFile>\n");
        self.put("snapshots.pvd", &pvd)
    }

    /// Number written so far.
    pub fn count(&self) -> usize {
        self.written.len()
    }

    /// Writes `name` whole: to a temporary file, then renamed over it.
    fn put(&self, name: &str, text: &str) -> Result<(), CliError> {
        let path = self.dir.join(name);
        let tmp = self.dir.join(format!(".{name}.tmp"));
        std::fs::write(&tmp, text)
            .and_then(|()| std::fs::rename(&tmp, &path))
            .map_err(|e| CliError::io(format!("--snapshots: writing {}: {e}", path.display())))
    }
}

/// A DataArray of `values`, one tuple of `components` per line.
fn array<T: std::fmt::Display>(
    out: &mut String,
    head: &str,
    components: usize,
    values: impl Iterator<Item = T>,
) {
    let _ = writeln!(out, "        <DataArray {head} format=\"ascii\">");
    for (k, v) in values.enumerate() {
        let sep = if (k + 1) % components == 0 { '\n' } else { ' ' };
        let _ = write!(out, "{v}{sep}");
    }
    out.push_str("        </DataArray>\n");
}

/// The particles as VTK XML PolyData: points at z = 0, one vertex cell each.
fn vtp(w: &World) -> String {
    let f = w.fluid();
    let n = f.len();
    let mut s = String::with_capacity(96 * n + 1024);
    s.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <PolyData>\n");
    let _ = writeln!(
        s,
        "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>\n    </FieldData>",
        w.time()
    );
    let _ = writeln!(
        s,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    s.push_str("      <PointData Scalars=\"density\" Vectors=\"velocity\">\n");
    let flat3 = |v: &[rill::Vec2]| v.iter().flat_map(|p| [p.x, p.y, 0.0]).collect::<Vec<_>>();
    array(
        &mut s,
        "type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\"",
        3,
        flat3(&f.v).into_iter(),
    );
    array(&mut s, "type=\"Float32\" Name=\"density\"", 1, f.rho.iter());
    array(&mut s, "type=\"Float32\" Name=\"pressure\"", 1, f.p.iter());
    array(&mut s, "type=\"UInt32\" Name=\"id\"", 1, f.id.iter());
    s.push_str("      </PointData>\n      <Points>\n");
    array(
        &mut s,
        "type=\"Float32\" Name=\"position\" NumberOfComponents=\"3\"",
        3,
        flat3(&f.x).into_iter(),
    );
    s.push_str("      </Points>\n      <Verts>\n");
    array(&mut s, "type=\"Int32\" Name=\"connectivity\"", 1, 0..n);
    array(&mut s, "type=\"Int32\" Name=\"offsets\"", 1, 1..=n);
    s.push_str("      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
    s
}

/// The particles as CSV, one row each (`CSV_HEADER`).
fn csv(w: &World) -> String {
    let f = w.fluid();
    let mut s = String::with_capacity(72 * f.len() + 80);
    s.push_str(CSV_HEADER);
    s.push('\n');
    for i in 0..f.len() {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{}",
            f.id[i], f.x[i].x, f.x[i].y, f.v[i].x, f.v[i].y, f.rho[i], f.p[i]
        );
    }
    s
}
