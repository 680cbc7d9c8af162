//! Ranks as threads of one process: the same collectives over shared
//! mailboxes, so that the decomposition's exchanges are tested (and can
//! run) without MPI.

use super::Ranks;
use std::sync::{Arc, Barrier, Mutex};

struct Mailboxes {
    /// `slots[to][from]`: the message in flight.
    slots: Vec<Mutex<Vec<Vec<u8>>>>,
    barrier: Barrier,
}

/// One thread's rank.
pub struct ThreadRank {
    rank: usize,
    boxes: Arc<Mailboxes>,
}

/// `n` ranks that exchange through shared memory: give each to its own
/// thread.
pub fn ranks(n: usize) -> Vec<ThreadRank> {
    assert!(n > 0, "at least one rank");
    let boxes = Arc::new(Mailboxes {
        slots: (0..n).map(|_| Mutex::new(vec![Vec::new(); n])).collect(),
        barrier: Barrier::new(n),
    });
    (0..n)
        .map(|rank| ThreadRank {
            rank,
            boxes: boxes.clone(),
        })
        .collect()
}

impl Ranks for ThreadRank {
    fn rank(&self) -> usize {
        self.rank
    }
    fn size(&self) -> usize {
        self.boxes.slots.len()
    }
    fn exchange(&self, send: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
        assert_eq!(send.len(), self.size(), "one message per rank");
        for (to, message) in send.into_iter().enumerate() {
            self.boxes.slots[to].lock().expect("mailbox")[self.rank] = message;
        }
        // Everyone has written; read this rank's row, then wait until all
        // have read before anyone writes the next round.
        self.boxes.barrier.wait();
        let got = std::mem::replace(
            &mut *self.boxes.slots[self.rank].lock().expect("mailbox"),
            vec![Vec::new(); self.size()],
        );
        self.boxes.barrier.wait();
        got
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_rank_receives_what_each_sent_it() {
        let handles: Vec<_> = ranks(3)
            .into_iter()
            .map(|r| {
                std::thread::spawn(move || {
                    let me = r.rank() as u8;
                    let mut rounds = Vec::new();
                    for round in 0..3u8 {
                        let send = (0..3u8).map(|to| vec![me, to, round]).collect();
                        rounds.push(r.exchange(send));
                    }
                    let dyn_r: &dyn Ranks = &r;
                    (me, rounds, dyn_r.all_gather(vec![me]))
                })
            })
            .collect();
        for h in handles {
            let (me, rounds, gathered) = h.join().unwrap();
            for (round, got) in rounds.iter().enumerate() {
                let expect: Vec<Vec<u8>> =
                    (0..3u8).map(|from| vec![from, me, round as u8]).collect();
                assert_eq!(got, &expect);
            }
            assert_eq!(gathered, vec![vec![0], vec![1], vec![2]]);
        }
    }
}
