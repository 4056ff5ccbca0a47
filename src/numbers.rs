//! Numbers a user types as text (command-line values, `// check:` headers), read with one
//! rule: decimal only, finite, inside a stated range. Each error says the range in the same
//! words the `--help` text uses ("a whole number from 1 to 16384"), so a message and the
//! documentation never disagree.
//!
//! The limits shared by every source of a number (the frame cap, the image size) live here
//! too, so the script API, the command line and the scene agree on them.

use std::net::SocketAddr;
use std::ops::Range;

/// The most frames one render may have, however they are counted: `frames`, `duration`,
/// the last key, `--frames`, `--frame`. The last frame index is `MAX_FRAMES - 1`.
pub const MAX_FRAMES: u32 = 10_000_000;

/// The largest image side, in pixels (devices may allow less).
pub const MAX_IMAGE_SIDE: u32 = 16384;

/// A whole number in `min ..= max`.
#[derive(Clone, Copy, Debug)]
pub struct Whole {
    pub min: u64,
    pub max: u64,
}

impl Whole {
    pub const fn new(min: u64, max: u64) -> Self {
        Self { min, max }
    }

    /// "a whole number from 1 to 16384": the phrase errors and help texts share.
    pub fn range(&self) -> String {
        format!("a whole number from {} to {}", self.min, self.max)
    }

    pub fn parse(&self, text: &str) -> Result<u64, String> {
        let t = text.trim();
        let expected = self.range();
        if t.is_empty() {
            return Err(format!("expected {expected}, found nothing"));
        }
        let lower = t.to_ascii_lowercase();
        if lower.starts_with("0x") || lower.starts_with("-0x") || lower.starts_with("+0x") {
            return Err(format!("`{t}` is hexadecimal; expected {expected}, written in decimal"));
        }
        let (negative, digits) = match t.strip_prefix('-') {
            Some(rest) => (true, rest),
            None => (false, t.strip_prefix('+').unwrap_or(t)),
        };
        if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
            return Err(format!("`{t}` is not a whole number; expected {expected}"));
        }
        if negative && digits.bytes().any(|b| b != b'0') {
            return Err(format!("{t} is negative; expected {expected}"));
        }
        // More digits than u64 holds is "too large", not a parse failure.
        let n = digits.parse::<u64>().unwrap_or(u64::MAX);
        if n < self.min {
            return Err(format!("{t} is below {}; expected {expected}", self.min));
        }
        if n > self.max {
            return Err(format!("{t} is above {}; expected {expected}", self.max));
        }
        Ok(n)
    }

    /// A parser for clap that yields `T` (the range must fit in `T`).
    pub fn parser<T>(self) -> impl Fn(&str) -> Result<T, String> + Clone + Send + Sync + 'static
    where
        T: TryFrom<u64>,
    {
        move |text| {
            let n = self.parse(text)?;
            T::try_from(n).map_err(|_| format!("{n} does not fit; expected {}", self.range()))
        }
    }
}

/// A finite decimal number between `min` and `max`, each end included or excluded.
#[derive(Clone, Copy, Debug)]
pub struct Decimal {
    pub min: f64,
    pub max: f64,
    /// Whether `min` itself is refused ("greater than 0").
    pub above_min: bool,
}

impl Decimal {
    /// `min ..= max`.
    pub const fn new(min: f64, max: f64) -> Self {
        Self { min, max, above_min: false }
    }

    /// `min < x <= max`.
    pub const fn above(min: f64, max: f64) -> Self {
        Self { min, max, above_min: true }
    }

    /// "a number from 0 to 1", or "a number above 0, up to 1000000".
    pub fn range(&self) -> String {
        if self.above_min {
            format!("a number above {}, up to {}", show(self.min), show(self.max))
        } else {
            format!("a number from {} to {}", show(self.min), show(self.max))
        }
    }

    pub fn parse(&self, text: &str) -> Result<f64, String> {
        let t = text.trim();
        let expected = self.range();
        if t.is_empty() {
            return Err(format!("expected {expected}, found nothing"));
        }
        let x: f64 =
            t.parse().map_err(|_| format!("`{t}` is not a number; expected {expected}"))?;
        if x.is_nan() {
            return Err(format!("`{t}` is not a number; expected {expected}"));
        }
        if x.is_infinite() {
            return Err(format!("`{t}` is infinite; expected {expected}"));
        }
        self.check(x).map_err(|why| format!("{t} {why}; expected {expected}"))?;
        Ok(x)
    }

    /// Whether `x` (finite) is in range; the reason when it is not.
    pub fn check(&self, x: f64) -> Result<(), String> {
        if x < self.min || (self.above_min && x == self.min) {
            return Err(if self.above_min {
                format!("is not above {}", show(self.min))
            } else {
                format!("is below {}", show(self.min))
            });
        }
        if x > self.max {
            return Err(format!("is above {}", show(self.max)));
        }
        Ok(())
    }

    /// A parser for clap.
    pub fn parser(self) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync + 'static {
        move |text| self.parse(text)
    }

    /// A parser for clap that yields an `f32` (the range must be one an `f32` holds).
    pub fn parser_f32(
        self,
    ) -> impl Fn(&str) -> Result<f32, String> + Clone + Send + Sync + 'static {
        move |text| self.parse(text).map(|x| x as f32)
    }
}

/// A number as people write it: 1000000, 0.001, 1e-9.
fn show(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() > 10 {
        format!("{x:e}")
    } else {
        plain
    }
}

/// A frame index, `0 ..= MAX_FRAMES - 1`.
pub const FRAME: Whole = Whole::new(0, MAX_FRAMES as u64 - 1);

/// `A..B`, half-open, inside the frame cap, never empty.
pub fn frame_range(text: &str) -> Result<Range<u32>, String> {
    let ends = Whole::new(0, MAX_FRAMES as u64);
    let rule = format!("frame numbers are whole numbers from 0 to {MAX_FRAMES}");
    let (a, b) = text
        .split_once("..")
        .ok_or_else(|| format!("`{text}` is not a range; write A..B, like 0..48 ({rule})"))?;
    let a = ends.parse(a).map_err(|e| format!("the start of {text}: {e}"))? as u32;
    let b = ends.parse(b).map_err(|e| format!("the end of {text}: {e}"))? as u32;
    if a >= b {
        let hint = if a < MAX_FRAMES { format!(", so use {a}..{}", a + 1) } else { String::new() };
        return Err(format!("{a}..{b} is empty; the end is excluded{hint} ({rule})"));
    }
    Ok(a..b)
}

/// `--frames`: a half-open range `A..B` as in Rust, or a render farm's frame list: items
/// separated by commas, each a frame `7`, an inclusive range `1-30`, or one with a step
/// `7-20:2` (Flamenco's `3, 5-10, 47-327`, OpenJD's `1-3,5,7-20:2`). A list is rendered
/// in ascending order; a frame given twice, a range that runs backwards and a step of 0
/// are errors.
pub fn frames(text: &str) -> Result<crate::frames::FrameSet, String> {
    if text.contains("..") {
        return frame_range(text).map(crate::frames::FrameSet::Range);
    }
    let items: Vec<&str> = text.split(',').map(str::trim).collect();
    // Each frame with the index of its item (8 bytes a frame: 80 MB at the frame cap).
    let mut frames: Vec<(u32, u32)> = Vec::new();
    for (k, item) in items.iter().enumerate() {
        let listed = frame_item(item)?;
        if frames.len() + listed.len() > MAX_FRAMES as usize {
            return Err(format!(
                "`{text}` names more than the {MAX_FRAMES} frames a scene may have"
            ));
        }
        frames.extend(listed.into_iter().map(|f| (f, k as u32)));
    }
    frames.sort_unstable();
    if let Some(pair) = frames.windows(2).find(|w| w[0].0 == w[1].0) {
        let (frame, a, b) = (pair[0].0, items[pair[0].1 as usize], items[pair[1].1 as usize]);
        return Err(format!(
            "frame {frame} is given twice, in `{a}` and in `{b}`; give each frame once"
        ));
    }
    Ok(crate::frames::FrameSet::List(frames.into_iter().map(|(f, _)| f).collect()))
}

/// One item of a frame list: `N`, `A-B` or `A-B:S`, its frames in order.
fn frame_item(item: &str) -> Result<Vec<u32>, String> {
    let rule = format!(
        "a frame list's items are N, A-B (inclusive) or A-B:S (every S-th), frame numbers from \
         0 to {}, like 1-30 or 3,5-10,47-327 (or a half-open range A..B)",
        MAX_FRAMES - 1
    );
    let number = |t: &str, what: &str| -> Result<u32, String> {
        FRAME
            .parse(t.trim())
            .map(|n| n as u32)
            .map_err(|e| format!("{what} of `{item}`: {e} ({rule})"))
    };
    if item.is_empty() {
        return Err(format!("an empty item in the frame list ({rule})"));
    }
    let (range, step) = match item.split_once(':') {
        Some((range, step)) => (range, Some(step)),
        None => (item, None),
    };
    let Some((a, b)) = range.split_once('-') else {
        return match step {
            Some(step) => Err(format!("`{item}`: a step needs a range, like 1-20:{step} ({rule})")),
            None => Ok(vec![number(item, "the frame")?]),
        };
    };
    let (a, b) = (number(a, "the start")?, number(b, "the end")?);
    if a > b {
        return Err(format!("`{item}` runs backwards; write {b}-{a}"));
    }
    let step = match step {
        Some(s) => Whole::new(1, MAX_FRAMES as u64)
            .parse(s.trim())
            .map_err(|e| format!("the step of `{item}`: {e}; 1 is every frame"))?
            as usize,
        None => 1,
    };
    Ok((a..=b).step_by(step).collect())
}

/// `I/N`: a shard index below a shard count from 1 to `MAX_FRAMES`; or `auto`, the index
/// and count of a Slurm array task (`SLURM_ARRAY_TASK_ID`, `_MIN`, `_STEP`, `_COUNT`); or
/// `auto/N`, the index of a Kubernetes Indexed Job (`JOB_COMPLETION_INDEX`) and N.
pub fn shard(text: &str) -> Result<crate::frames::Shard, String> {
    shard_from(text, |name| std::env::var(name).ok())
}

/// [`shard`], with the environment read through `env`.
pub fn shard_from(
    text: &str,
    env: impl Fn(&str) -> Option<String>,
) -> Result<crate::frames::Shard, String> {
    let rule = format!("N is a whole number from 1 to {MAX_FRAMES} and I one from 0 to N - 1");
    let (i, n) = text.split_once('/').unwrap_or((text, ""));
    if text == "auto" {
        return slurm_shard(&env);
    }
    let n = Whole::new(1, MAX_FRAMES as u64).parse(n).map_err(|e| match text.split_once('/') {
        Some(_) => format!("the count of {text}: {e}"),
        None => format!("`{text}` is not a shard; write I/N, like 0/3, or auto ({rule})"),
    })? as u32;
    let i = match i {
        "auto" => {
            let index = env("JOB_COMPLETION_INDEX").ok_or_else(|| {
                format!(
                    "--shard auto/{n} reads the index from JOB_COMPLETION_INDEX (a Kubernetes \
                     Indexed Job), which is not set; give --shard I/{n}, or --shard auto in a \
                     Slurm array job"
                )
            })?;
            Whole::new(0, n as u64 - 1)
                .parse(index.trim())
                .map_err(|e| format!("JOB_COMPLETION_INDEX for --shard auto/{n}: {e}"))?
        }
        i => Whole::new(0, n as u64 - 1)
            .parse(i)
            .map_err(|e| format!("the index of {text}: {e} ({rule})"))?,
    };
    Ok(crate::frames::Shard { index: i as u32, count: n })
}

/// The shard of a Slurm array task: index `(ID - MIN) / STEP` of `COUNT`.
fn slurm_shard(env: &impl Fn(&str) -> Option<String>) -> Result<crate::frames::Shard, String> {
    let names = "SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT";
    let read = |name: &str| -> Result<u64, String> {
        let value = env(name).ok_or_else(|| {
            format!(
                "--shard auto reads {names} (a Slurm array job, sbatch --array=0-3), and \
                 {name} is not set; give --shard I/N, or --shard auto/N in a Kubernetes \
                 Indexed Job (JOB_COMPLETION_INDEX)"
            )
        })?;
        Whole::new(0, u32::MAX as u64).parse(value.trim()).map_err(|e| format!("{name}: {e}"))
    };
    let (id, min, count) = (
        read("SLURM_ARRAY_TASK_ID")?,
        read("SLURM_ARRAY_TASK_MIN")?,
        read("SLURM_ARRAY_TASK_COUNT")?,
    );
    let step = match env("SLURM_ARRAY_TASK_STEP") {
        Some(_) => read("SLURM_ARRAY_TASK_STEP")?.max(1),
        None => 1,
    };
    let offset = id.checked_sub(min).filter(|o| o % step == 0);
    match offset.map(|o| o / step) {
        Some(index) if index < count && count <= MAX_FRAMES as u64 => {
            Ok(crate::frames::Shard { index: index as u32, count: count as u32 })
        }
        _ => Err(format!(
            "--shard auto: task {id} of an array from {min} with step {step} and {count} tasks \
             is not one of a range of tasks; give the array as a range, like --array=0-15 or \
             1-31:2, or use --shard I/N"
        )),
    }
}

/// `IP:PORT`, a port from 0 to 65535.
pub fn address(text: &str) -> Result<SocketAddr, String> {
    text.trim().parse().map_err(|_| {
        format!(
            "`{text}` is not an address; expected IP:PORT with a port from 0 to 65535, like \
             127.0.0.1:7878 (port 0 picks a free one)"
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::Shard;

    #[test]
    fn frame_lists_in_the_farms_syntax_give_their_frames_in_order() {
        use crate::frames::FrameSet;
        let list = |text: &str| match frames(text) {
            Ok(FrameSet::List(list)) => list,
            other => panic!("{text}: {other:?}"),
        };
        assert_eq!(frames("0..48"), Ok(FrameSet::Range(0..48)));
        assert_eq!(list("7"), [7]);
        assert_eq!(list("1-4"), [1, 2, 3, 4]);
        assert_eq!(list("3, 5-7, 47-49"), [3, 5, 6, 7, 47, 48, 49]);
        assert_eq!(list("1-3,5,7-13:2"), [1, 2, 3, 5, 7, 9, 11, 13]);
        assert_eq!(list("10,2-3"), [2, 3, 10], "rendered in ascending order");
        assert_eq!(list("0-9999999:5000000"), [0, 5_000_000]);
    }

    #[test]
    fn a_list_of_frames_reads_back_as_the_same_frames() {
        use crate::frames::list_text;
        let back = |indices: &[u32]| match frames(&list_text(indices)) {
            Ok(crate::frames::FrameSet::List(list)) => list,
            other => panic!("{indices:?} as {}: {other:?}", list_text(indices)),
        };
        assert_eq!(list_text(&(0..48).collect::<Vec<_>>()), "0-47");
        assert_eq!(list_text(&[1, 3, 5, 7]), "1-7:2");
        assert_eq!(list_text(&[3, 5, 6, 7, 8, 10]), "3,5-8,10");
        assert_eq!(list_text(&[7]), "7");
        for indices in [
            vec![0, 1],
            vec![0, 2],
            vec![0, 2, 3, 4, 9, 14, 19, 20],
            vec![5, 9, 13, 14, 15, 100, 1000, 1001],
            (0..1000).filter(|i| i % 3 != 0).collect(),
        ] {
            assert_eq!(back(&indices), indices);
        }
    }

    #[test]
    fn a_bad_frame_list_says_what_is_wrong() {
        for (text, says) in [
            ("5-10,7", "frame 7 is given twice, in `5-10` and in `7`"),
            ("1,1", "frame 1 is given twice, in `1` and in `1`"),
            ("10-5", "`10-5` runs backwards; write 5-10"),
            ("1-20:0", "the step of `1-20:0`"),
            ("7:2", "a step needs a range"),
            ("1,,2", "an empty item"),
            ("1-x", "the end of `1-x`"),
            ("10000000", "from 0 to 9999999"),
            ("0-9999999,0-9999999", "more than the 10000000 frames"),
        ] {
            let e = frames(text).unwrap_err();
            assert!(e.contains(says), "{text}: {e}");
        }
    }

    #[test]
    fn shard_auto_reads_slurm_and_kubernetes_array_variables() {
        fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
            move |name| vars.iter().find(|(k, _)| *k == name).map(|(_, v)| v.to_string())
        }
        let slurm = [
            ("SLURM_ARRAY_TASK_ID", "5"),
            ("SLURM_ARRAY_TASK_MIN", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ];
        assert_eq!(shard_from("auto", env(&slurm)), Ok(Shard { index: 2, count: 4 }));
        let stepped = [
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "8"),
        ];
        assert_eq!(shard_from("auto", env(&stepped)), Ok(Shard { index: 3, count: 8 }));
        let k8s = [("JOB_COMPLETION_INDEX", "3")];
        assert_eq!(shard_from("auto/4", env(&k8s)), Ok(Shard { index: 3, count: 4 }));
        assert_eq!(shard_from("1/4", env(&[])), Ok(Shard { index: 1, count: 4 }));
        let e = shard_from("auto", env(&[])).unwrap_err();
        assert!(e.contains("SLURM_ARRAY_TASK_ID") && e.contains("JOB_COMPLETION_INDEX"), "{e}");
        let e = shard_from("auto/4", env(&[])).unwrap_err();
        assert!(e.contains("JOB_COMPLETION_INDEX") && e.contains("not set"), "{e}");
        let e = shard_from("auto/4", env(&[("JOB_COMPLETION_INDEX", "4")])).unwrap_err();
        assert!(e.contains("JOB_COMPLETION_INDEX"), "{e}");
        let uneven = [
            ("SLURM_ARRAY_TASK_ID", "4"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ];
        let e = shard_from("auto", env(&uneven)).unwrap_err();
        assert!(e.contains("--array=0-15"), "{e}");
    }

    #[test]
    fn whole_numbers_refuse_every_non_decimal_form_and_say_the_range() {
        let w = Whole::new(1, 16384);
        assert_eq!(w.parse("16384"), Ok(16384));
        assert_eq!(w.parse(" 7 "), Ok(7));
        assert_eq!(w.parse("+7"), Ok(7));
        for bad in ["", "0", "-1", "16385", "0x10", "1.5", "1e3", "nan", "inf", "abc", "-", "+"] {
            let e = w.parse(bad).unwrap_err();
            assert!(e.contains("a whole number from 1 to 16384"), "{bad}: {e}");
        }
        assert!(w.parse("99999999999999999999999").unwrap_err().contains("above 16384"));
        assert!(w.parse("-0").unwrap_err().contains("below 1"));
        assert_eq!(Whole::new(0, 5).parse("-0"), Ok(0));
    }

    #[test]
    fn decimals_refuse_nan_infinity_and_out_of_range_and_say_the_range() {
        let d = Decimal::new(0.0, 1.0);
        assert_eq!(d.parse("0"), Ok(0.0));
        assert_eq!(d.parse("1"), Ok(1.0));
        assert_eq!(d.parse("5e-1"), Ok(0.5));
        for bad in ["", "nan", "NaN", "inf", "-inf", "infinity", "-0.1", "1.01", "0x1", "1e400"] {
            let e = d.parse(bad).unwrap_err();
            assert!(e.contains("a number from 0 to 1"), "{bad}: {e}");
        }
        let above = Decimal::above(0.0, 1e6);
        assert!(above.parse("0").unwrap_err().contains("not above 0"));
        assert!(above.range().contains("above 0, up to 1000000"), "{}", above.range());
    }

    #[test]
    fn frame_ranges_are_half_open_capped_and_never_empty() {
        assert_eq!(frame_range("0..48"), Ok(0..48));
        assert!(frame_range("5..5").unwrap_err().contains("5..6"));
        assert!(frame_range("3").is_err());
        assert_eq!(frame_range(&format!("0..{MAX_FRAMES}")), Ok(0..MAX_FRAMES));
        assert!(frame_range(&format!("0..{}", MAX_FRAMES + 1)).unwrap_err().contains("above"));
        let e = frame_range(&format!("{MAX_FRAMES}..{MAX_FRAMES}")).unwrap_err();
        assert!(e.contains("is empty"), "{e}");
    }

    #[test]
    fn shards_need_an_index_below_the_count() {
        assert_eq!(shard("1/3"), Ok(crate::frames::Shard { index: 1, count: 3 }));
        assert!(shard("3/3").unwrap_err().contains("from 0 to 2"));
        assert!(shard("0/0").unwrap_err().contains("from 1 to"));
        assert!(shard("-1/3").is_err());
    }
}
