//! Which stored positions each lane of a quasi-steady run solves, and in which order: the
//! initial blocks ([`lane_blocks`]), then a [`Schedule`] the lanes share, so that a lane that
//! has run out of positions takes half of what another has not reached.

use std::collections::VecDeque;

/// The blocks of stored positions (`start..end`) each lane solves, in order, for `total`
/// positions, `lanes` lanes (at least one) and, with `--shard`, shard `(index, count)`.
///
/// With `images = (quarter, reflect)` (see [`Images`](super::Images)) the positions repeat
/// every quarter turn; the positions of a quarter turn solved from their neighbours are all of
/// them, or with `reflect` those up to its middle, the others starting from their reflections.
/// A shard takes the same contiguous slice of those, each of its lanes the same part of that
/// slice, and a lane solves its part, then the reflections of its part, in every quarter turn
/// in order: so it has solved the source of each of its guesses itself, earlier. Without images
/// this is one contiguous block per lane.
pub(crate) fn lane_blocks(
    total: usize,
    images: Option<(usize, bool)>,
    shard: Option<(usize, usize)>,
    lanes: usize,
) -> Vec<Vec<(usize, usize)>> {
    let (period, reflect) = images.unwrap_or((total, false));
    let period = period.max(1);
    let own = if reflect { period / 2 + 1 } else { period };
    let (index, count) = shard.unwrap_or((0, 1));
    let (a, b) = (index * own / count, (index + 1) * own / count);
    let lanes = lanes.clamp(1, (b - a).max(1));
    (0..lanes)
        .map(|l| {
            let (la, lb) = (a + l * (b - a) / lanes, a + (l + 1) * (b - a) / lanes);
            let mut slice = vec![(la, lb)];
            // The reflections `period - r` of its `r` in `1 .. period / 2` (exclusive).
            let (lo, hi) = (la.max(1), lb.min(period.div_ceil(2)));
            if reflect && lo < hi {
                slice.push((period - hi + 1, period - lo + 1));
            }
            (0..total.div_ceil(period))
                .flat_map(|p| {
                    slice
                        .iter()
                        .map(move |&(x, y)| (p * period + x, (p * period + y).min(total)))
                })
                .filter(|&(start, end)| start < end)
                .collect()
        })
        .collect()
}

/// The fewest positions solved from their neighbours that a lane takes from another: its first
/// starts from rest (at n = 0.2 about 2.5 times a warm position's iterations).
const FEWEST_FROM_NEIGHBOURS: usize = 8;

/// What a lane does next.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Next {
    /// Solve this stored position.
    Solve(usize),
    /// Wait until another position is stored: the source of this lane's next guess is being
    /// solved by another lane, or only another lane's run is left and none can be taken yet.
    Wait,
    /// Nothing is left for this lane.
    Done,
}

/// The positions left to solve, shared by the lanes (behind a lock). Each lane takes its own
/// runs of positions in order, each run warm-started along itself; one that has none left
/// takes the upper half of the longest run another lane has not reached, when the sources of
/// all its guesses are stored (and, for positions solved from their neighbours, when it is worth
/// a start from rest). So no lane idles while another has a long run ahead of it, and every
/// guess is still the image of a stored position.
#[derive(Debug)]
pub(crate) struct Schedule {
    /// Per lane, its runs `next..end` in order (the front one being solved).
    queues: Vec<VecDeque<(usize, usize)>>,
    /// Whether each stored position is stored.
    stored: Vec<bool>,
    /// The position each one's guess comes from (`None`: from its neighbours).
    source: Vec<Option<usize>>,
}

impl Schedule {
    /// A schedule of `blocks` (per lane, in order; positions already stored are skipped), with
    /// `stored` the positions already stored and `source` the source of each one's guess.
    pub(crate) fn new(
        blocks: &[Vec<(usize, usize)>],
        stored: Vec<bool>,
        source: Vec<Option<usize>>,
    ) -> Self {
        let queues = blocks
            .iter()
            .map(|runs| {
                let mut q = VecDeque::new();
                for &(start, end) in runs {
                    // The runs of positions not yet stored.
                    let mut s = start;
                    while s < end {
                        if stored[s] {
                            s += 1;
                            continue;
                        }
                        let e = (s..end).find(|&e| stored[e]).unwrap_or(end);
                        q.push_back((s, e));
                        s = e;
                    }
                }
                q
            })
            .collect();
        Self {
            queues,
            stored,
            source,
        }
    }

    /// The first position of the first lane with any.
    pub(crate) fn first(&self) -> Option<usize> {
        self.queues.iter().find_map(|q| q.front().map(|&(s, _)| s))
    }

    /// Positions not yet handed to a lane.
    pub(crate) fn left(&self) -> usize {
        self.queues.iter().flatten().map(|&(s, e)| e - s).sum()
    }

    /// Records that position `s` is stored.
    pub(crate) fn store(&mut self, s: usize) {
        self.stored[s] = true;
    }

    /// The next position of lane `lane`.
    pub(crate) fn next(&mut self, lane: usize) -> Next {
        let queue = &mut self.queues[lane];
        while queue.front().is_some_and(|&(s, e)| s >= e) {
            queue.pop_front();
        }
        if let Some(run) = queue.front_mut() {
            let s = run.0;
            if self.source[s].is_some_and(|src| !self.stored[src]) {
                return Next::Wait;
            }
            run.0 += 1;
            return Next::Solve(s);
        }
        match self.take(lane) {
            Some((s, e)) => {
                self.queues[lane].push_back((s + 1, e));
                Next::Solve(s)
            }
            None if self.left() > 0 => Next::Wait,
            None => Next::Done,
        }
    }

    /// Takes the upper half of the longest run of another lane that can be taken now, leaving
    /// it the lower half.
    fn take(&mut self, lane: usize) -> Option<(usize, usize)> {
        let mut best: Option<(usize, usize, usize)> = None;
        for (l, queue) in self.queues.iter().enumerate() {
            if l == lane {
                continue;
            }
            for (i, &(s, e)) in queue.iter().enumerate() {
                if e < s + 2 {
                    continue;
                }
                let mid = s + (e - s) / 2;
                let taken = e - mid;
                let guessed = self.source[mid].is_some();
                let ready = (mid..e).all(|p| self.source[p].is_none_or(|src| self.stored[src]));
                let worth = guessed || taken >= FEWEST_FROM_NEIGHBOURS;
                if ready && worth && best.is_none_or(|(.., t)| taken > t) {
                    best = Some((l, i, taken));
                }
            }
        }
        let (l, i, _) = best?;
        let run = &mut self.queues[l][i];
        let mid = run.0 + (run.1 - run.0) / 2;
        let end = std::mem::replace(&mut run.1, mid);
        Some((mid, end))
    }
}

#[cfg(test)]
mod tests {
    use super::super::image_source;
    use super::{lane_blocks, Next, Schedule};

    #[test]
    fn without_a_period_each_lane_takes_one_contiguous_block() {
        assert_eq!(lane_blocks(10, None, None, 1), vec![vec![(0, 10)]]);
        assert_eq!(
            lane_blocks(10, None, None, 3),
            vec![vec![(0, 3)], vec![(3, 6)], vec![(6, 10)]]
        );
        // Shards split the positions first, then their lanes.
        assert_eq!(
            lane_blocks(10, None, Some((1, 2)), 2),
            vec![vec![(5, 7)], vec![(7, 10)]]
        );
        // Never more lanes than positions.
        assert_eq!(
            lane_blocks(2, None, None, 8),
            vec![vec![(0, 1)], vec![(1, 2)]]
        );
    }

    #[test]
    fn a_lane_solves_the_source_of_each_of_its_guesses_before_it() {
        for (total, quarter, reflect, shards, lanes) in [
            (999, 500, false, 1, 2),
            (999, 500, true, 1, 2),
            (1000, 500, true, 3, 2),
            (14, 10, false, 1, 2),
            (14, 10, true, 1, 2),
            (50, 25, true, 3, 2),
            (50, 25, false, 3, 2),
            (7, 10, true, 1, 3),
        ] {
            let case = format!("{total} positions, quarter {quarter}, reflect {reflect}");
            // (shard, lane, order within the lane) of each position.
            let mut owner = vec![None; total];
            for k in 0..shards {
                let shard = (shards > 1).then_some((k, shards));
                for (l, blocks) in lane_blocks(total, Some((quarter, reflect)), shard, lanes)
                    .iter()
                    .enumerate()
                {
                    let mut order = 0;
                    for &(start, end) in blocks {
                        for (s, o) in owner.iter_mut().enumerate().take(end).skip(start) {
                            assert!(o.is_none(), "{case}: position {s} in two lanes");
                            *o = Some((k, l, order));
                            order += 1;
                        }
                    }
                }
            }
            let mut solved = 0;
            for s in 0..total {
                let (k, l, order) = owner[s].unwrap_or_else(|| panic!("{case}: {s} in no lane"));
                match image_source(s, quarter, reflect) {
                    Some(src) => {
                        let (ks, ls, os) = owner[src].expect("source in a lane");
                        assert!(src < total);
                        assert_eq!((ks, ls), (k, l), "{case}: position {s} from {src}");
                        assert!(os < order, "{case}: position {s} before its source {src}");
                    }
                    None => solved += 1,
                }
            }
            // Only the positions of the first quarter turn, or of its first half, start from
            // their neighbours.
            let expected = match reflect {
                true => total.min(quarter / 2 + 1),
                false => total.min(quarter),
            };
            assert_eq!(solved, expected, "{case}");
        }
        assert_eq!(
            lane_blocks(14, Some((10, false)), None, 2),
            vec![vec![(0, 5), (10, 14)], vec![(5, 10)]]
        );
        // 0 ..= 5 solved, 6 ..= 9 from the reflections of 4 ..= 1, then a quarter turn on.
        assert_eq!(
            lane_blocks(14, Some((10, true)), None, 2),
            vec![
                vec![(0, 3), (8, 10), (10, 13)],
                vec![(3, 6), (6, 8), (13, 14)]
            ]
        );
    }

    /// Plays a schedule out with lanes of the given speeds (time per position): checks that
    /// every position is solved exactly once, none before the source of its guess is stored,
    /// and returns each lane's positions in order and the time it ran out of them.
    fn play(
        total: usize,
        images: Option<(usize, bool)>,
        speeds: &[f64],
        stored: Vec<bool>,
    ) -> (Vec<Vec<usize>>, Vec<f64>) {
        let source: Vec<Option<usize>> = (0..total)
            .map(|s| images.and_then(|(q, r)| image_source(s, q, r)))
            .collect();
        let blocks = lane_blocks(total, images, None, speeds.len());
        let mut schedule = Schedule::new(&blocks, stored.clone(), source.clone());
        let mut done = stored;
        let lanes = speeds.len();
        // Each lane's position in progress and when it finishes.
        let mut busy: Vec<Option<(usize, f64)>> = vec![None; lanes];
        let mut clock = vec![0.0; lanes];
        let mut order = vec![Vec::new(); lanes];
        let mut finished: Vec<Option<f64>> = vec![None; lanes];
        loop {
            let mut waiting = false;
            for l in 0..lanes {
                if busy[l].is_some() || finished[l].is_some() {
                    continue;
                }
                match schedule.next(l) {
                    Next::Solve(s) => {
                        assert!(!done[s], "position {s} solved twice");
                        if let Some(src) = source[s] {
                            assert!(done[src], "position {s} before its source {src}");
                        }
                        order[l].push(s);
                        busy[l] = Some((s, clock[l] + speeds[l]));
                    }
                    Next::Wait => waiting = true,
                    Next::Done => finished[l] = Some(clock[l]),
                }
            }
            // The lane that finishes first stores its position; waiting lanes catch up.
            let Some(l) = (0..lanes)
                .filter(|&l| busy[l].is_some())
                .min_by(|&a, &b| busy[a].unwrap().1.total_cmp(&busy[b].unwrap().1))
            else {
                assert!(!waiting, "lanes wait with nothing in progress");
                break;
            };
            let (s, t) = busy[l].take().unwrap();
            clock[l] = t;
            done[s] = true;
            schedule.store(s);
            // Lanes that waited start their next position now.
            for k in 0..lanes {
                if busy[k].is_none() && finished[k].is_none() {
                    clock[k] = clock[k].max(t);
                }
            }
        }
        assert!(done.iter().all(|&d| d), "every position solved");
        (order, finished.into_iter().map(Option::unwrap).collect())
    }

    #[test]
    fn a_lane_out_of_positions_takes_half_of_another_ones_run() {
        // Equal lanes keep their blocks, in order, but for the odd position at the end.
        let images = Some((500, true));
        let (order, end) = play(1000, images, &[1.0, 1.0], vec![false; 1000]);
        let blocks = lane_blocks(1000, images, None, 2);
        for (o, b) in order.iter().zip(&blocks) {
            let planned: Vec<usize> = b.iter().flat_map(|&(s, e)| s..e).collect();
            let kept = o.iter().zip(&planned).take_while(|(a, b)| a == b).count();
            assert!(kept + 2 >= planned.len(), "{kept} of {}", planned.len());
        }
        assert!((end[0] - end[1]).abs() <= 1.0, "lanes end at {end:?}");
        // A lane 25 % slower (as measured at 181k cells): without taking, the other would idle
        // a ninth of the time; with it both end within a position of each other.
        let (order, end) = play(1000, images, &[1.0, 1.25], vec![false; 1000]);
        let (fast, slow) = (order[0].len(), order[1].len());
        assert!(fast > slow + 100, "{fast} positions against {slow}");
        assert!((end[0] - end[1]).abs() <= 1.25, "lanes end at {end:?}");
        // Without images the runs are solved from neighbours: a lane takes half of one only
        // when that is long enough to pay for a start from rest.
        let (order, _) = play(100, None, &[1.0, 3.0], vec![false; 100]);
        assert!(order[0].len() > 60, "{} of 100", order[0].len());
        assert!(order.iter().flatten().all(|&s| s < 100));
        let (order, _) = play(20, None, &[1.0, 3.0], vec![false; 20]);
        assert_eq!(order[1], (10..20).collect::<Vec<_>>(), "too short to take");
    }

    #[test]
    fn a_resumed_schedule_skips_the_stored_positions_and_waits_for_sources() {
        let images = Some((10, true));
        // Positions stored by an earlier run, with gaps (taken halves of runs).
        let mut stored = vec![false; 14];
        for s in [0, 1, 4, 5, 12] {
            stored[s] = true;
        }
        let (order, _) = play(14, images, &[1.0, 1.0], stored.clone());
        let mut solved: Vec<usize> = order.concat();
        solved.sort_unstable();
        let expected: Vec<usize> = (0..14).filter(|&s| !stored[s]).collect();
        assert_eq!(solved, expected);
        // A lane whose next guess's source is in another lane's hands waits for it.
        let source = (0..14).map(|s| image_source(s, 10, true)).collect();
        let mut schedule = Schedule::new(&[vec![(6, 8)], vec![(3, 4)]], vec![false; 14], source);
        assert_eq!(schedule.next(0), Next::Wait, "6 needs 4");
        assert_eq!(schedule.next(1), Next::Solve(3));
        assert_eq!(schedule.next(1), Next::Wait, "7 needs 3, not yet stored");
        schedule.store(3);
        assert_eq!(schedule.next(1), Next::Solve(7), "taken from lane 0");
        assert_eq!(schedule.next(0), Next::Wait, "6 still needs 4");
        schedule.store(4);
        assert_eq!(schedule.next(0), Next::Solve(6));
        assert_eq!(schedule.next(0), Next::Done);
        assert_eq!(schedule.next(1), Next::Done);
    }
}
