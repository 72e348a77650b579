//! Reads a TUM trajectory, converts it, and writes KITTI poses with a times file:
//! `cargo run --release -p quat-io --example tum_to_kitti -- IN.tum OUT.txt OUT_times.txt`.

use quat_io::pipeline::{self, ConvertOptions, Meaning, Output};
use quat_io::{Format, ReadOptions, Repr, TimeUnit};

fn main() -> Result<(), quat_io::Error> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [input, poses, times] = args.as_slice() else {
        eprintln!("usage: tum_to_kitti IN.tum OUT.txt OUT_times.txt");
        std::process::exit(2);
    };
    let opts = ConvertOptions {
        read: ReadOptions::new(Format::Tum),
        input: Meaning::default(),
        output: Output {
            path: Some(poses.clone()),
            format: Format::Kitti,
            times: Some(times.clone()),
            repr: Repr::Quat(Default::default()),
            time_unit: TimeUnit::S,
            meaning: Meaning::default(),
        },
        invalid: Default::default(),
        duplicates: Default::default(),
        unsorted: Default::default(),
        renormalize: None,
        signs: Default::default(),
        resample: None,
    };
    let s = pipeline::convert_file(input, &opts, &mut |_| Ok(()))?;
    eprintln!("{} rows read, {} written", s.read, s.written);
    Ok(())
}
