use quat_io::pipeline::{self, ConvertOptions, GapPolicy, Meaning, Output, Resample};
use quat_io::{Format, ReadOptions, Repr, TimeUnit};
fn main() -> Result<(), quat_io::Error> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let opts = ConvertOptions {
        read: ReadOptions::new(Format::Tum),
        input: Meaning::default(),
        output: Output {
            path: (args[1] != "-").then(|| args[1].clone()),
            format: Format::Tum,
            times: None,
            repr: Repr::Quat(Default::default()),
            time_unit: TimeUnit::S,
            meaning: Meaning::default(),
        },
        invalid: Default::default(),
        duplicates: Default::default(),
        unsorted: Default::default(),
        renormalize: None,
        signs: Default::default(),
        resample: Resample::from_request(
            Some(&args[2]),
            None,
            Default::default(),
            None,
            GapPolicy::Split,
        )?,
    };
    let t = std::time::Instant::now();
    let s = pipeline::convert_file(&args[0], &opts, &mut |_| Ok(()))?;
    eprintln!(
        "{} rows read, {} written in {:?}",
        s.read,
        s.written,
        t.elapsed()
    );
    Ok(())
}
