//! Which frames a command renders, written once: the frames of a scene a job asks for
//! ([`FrameSet`]), and one machine's share of a job's frames ([`Shard`]), with one rule for
//! `render`, `watch` and `check`.

use std::ops::Range;

use crate::{Error, Result};

/// The frames of a scene a job asks for.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum FrameSet {
    /// Every frame of the scene.
    #[default]
    All,
    /// The frames of a half-open range of indices (`--frames A..B`, `--frame N`); past the
    /// scene's last frame they show its last picture.
    Range(Range<u32>),
    /// These frames, in this order (a check scene's `frames=0,3` header; the gallery's
    /// contact sheets).
    List(Vec<u32>),
    /// `n` frames spread evenly over the animation from its first, `k * count / n` (each
    /// frame once when the scene has fewer): `footlight bench`'s sample.
    Spread(u32),
}

impl FrameSet {
    /// The frame indices of a scene of `count` frames, in order.
    pub fn indices(&self, count: u32) -> Vec<u32> {
        match self {
            FrameSet::All => (0..count).collect(),
            FrameSet::Range(range) => range.clone().collect(),
            FrameSet::List(list) => list.clone(),
            FrameSet::Spread(n) => {
                let n = (*n).clamp(1, count.max(1));
                // In u64: count * k can pass u32::MAX at the frame cap.
                (0..n).map(|k| (k as u64 * count as u64 / n as u64) as u32).collect()
            }
        }
    }

    /// Whether every frame a list names is a frame of a scene of `count` frames (a range
    /// may run past the end: its frames there show the last picture).
    pub fn within(&self, count: u32) -> std::result::Result<(), String> {
        match self {
            FrameSet::List(list) => match list.iter().find(|&&f| f >= count) {
                Some(f) => Err(format!(
                    "frame {f} is past the scene's last frame: it has {count} frame(s), 0-{}; \
                     list frames from 0 to {}",
                    count - 1,
                    count - 1
                )),
                None => Ok(()),
            },
            _ => Ok(()),
        }
    }

    /// The frames in words, for messages: "frames 10..12", "the scene's 48 frames".
    pub fn describe(&self, count: u32) -> String {
        match self {
            FrameSet::All => format!("the scene's {count} frame(s), 0..{count}"),
            FrameSet::Range(r) => format!("frames {}..{}", r.start, r.end),
            FrameSet::List(list) => format!("frames {list:?}"),
            FrameSet::Spread(n) => format!("{n} frame(s) spread over the scene's {count}"),
        }
    }
}

/// `--shard I/N`: one of N machines' share of a job's frames. The job's frames are
/// numbered from 0, and the shard takes those whose number is I mod N. A frame's number is
/// its index in the animation for `render` (so shards of one animation never overlap,
/// whatever `--frames` says), and its place in the whole list for `check` (every scene's
/// frames, one scene after another). The bytes of each frame are the same however the job
/// is split.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Shard {
    pub index: u32,
    pub count: u32,
}

impl Shard {
    /// Whether the frame numbered `number` is this shard's.
    pub fn takes(&self, number: u64) -> bool {
        number % self.count as u64 == self.index as u64
    }

    /// The error for a shard that leaves a job nothing to `task` ("render", "check"):
    /// `what` says which frames it had. A job that writes no frame must not look like a
    /// success.
    pub fn left_nothing(&self, task: &str, what: &str) -> Error {
        let (i, n) = (self.index, self.count);
        Error::User(format!(
            "nothing to {task}: --shard {i}/{n} takes the frames numbered {i} mod {n}, and \
             none of {what} is; use fewer shards or more frames"
        ))
    }
}

/// The frames a render of a scene of `count` frames writes: the set asked for, then the
/// shard's share of them (by frame index). Nothing to render is an error that says why, as
/// is a listed frame past the last of an `animated` scene (a still's frames are all its
/// one picture, however many are asked for).
pub fn render_indices(
    set: &FrameSet,
    shard: Option<Shard>,
    count: u32,
    animated: bool,
) -> Result<Vec<u32>> {
    if animated {
        set.within(count).map_err(Error::User)?;
    }
    let indices: Vec<u32> = set
        .indices(count)
        .into_iter()
        .filter(|&f| shard.is_none_or(|s| s.takes(f as u64)))
        .collect();
    match shard {
        Some(shard) if indices.is_empty() => {
            Err(shard.left_nothing("render", &set.describe(count)))
        }
        _ => Ok(indices),
    }
}

/// Ascending frame indices in the farms' list syntax, as `--frames` reads them back: runs
/// of consecutive frames as `A-B`, of three or more a step apart as `A-B:S`, the rest one
/// by one (`0-47`, `1-99:2`, `3,5-10`).
pub fn list_text(indices: &[u32]) -> String {
    let mut items = Vec::new();
    let mut k = 0;
    while k < indices.len() {
        let first = indices[k];
        let step = indices.get(k + 1).map_or(0, |&next| next - first);
        let mut end = k;
        while step > 0 && indices.get(end + 1) == Some(&(indices[end] + step)) {
            end += 1;
        }
        let run = end - k + 1;
        if step == 1 && run >= 2 {
            items.push(format!("{first}-{}", indices[end]));
        } else if run >= 3 {
            items.push(format!("{first}-{}:{step}", indices[end]));
        } else {
            items.push(first.to_string());
            end = k;
        }
        k = end + 1;
    }
    items.join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_set_gives_the_frames_it_names() {
        assert_eq!(FrameSet::All.indices(3), [0, 1, 2]);
        assert_eq!(FrameSet::Range(10..12).indices(3), [10, 11]);
        assert_eq!(FrameSet::List(vec![3, 0]).indices(5), [3, 0]);
        assert_eq!(FrameSet::Spread(3).indices(48), [0, 16, 32]);
        assert_eq!(FrameSet::Spread(5).indices(2), [0, 1], "each frame once when fewer");
        assert_eq!(FrameSet::Spread(2).indices(10_000_000), [0, 5_000_000]);
    }

    #[test]
    fn shards_split_a_render_by_frame_index_without_overlap_or_gap() {
        let set = FrameSet::Range(5..12);
        let shards: Vec<Vec<u32>> = (0..3)
            .map(|index| render_indices(&set, Some(Shard { index, count: 3 }), 48, true).unwrap())
            .collect();
        assert_eq!(shards[0], [6, 9]);
        assert_eq!(shards[1], [7, 10]);
        assert_eq!(shards[2], [5, 8, 11]);
        let mut all: Vec<u32> = shards.concat();
        all.sort();
        assert_eq!(all, render_indices(&set, None, 48, true).unwrap());
    }

    #[test]
    fn a_shard_that_leaves_nothing_says_so() {
        let err = render_indices(&FrameSet::All, Some(Shard { index: 2, count: 3 }), 2, true);
        let text = err.unwrap_err().to_string();
        assert!(text.contains("--shard 2/3") && text.contains("0..2"), "{text}");
    }
}
