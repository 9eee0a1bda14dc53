//! Jobs side by side on threads (feature `parallel`): the phases after the Delaunay
//! triangulation cut their work into parts and hand them to [`run_each`].

use std::sync::Mutex;
use std::vec::Vec;

/// Calls `job` on every item, on up to `items.len()` threads (the calling thread is one
/// of them), and returns the results in the items' order. Threads take the next item
/// left when they finish one, so a thread the system cannot start only leaves more
/// items to the others: every item is done exactly once whatever the system allows.
/// `None` only when a job panicked (then the scope also propagates the panic).
pub(crate) fn run_each<I, T, F>(items: Vec<I>, job: F) -> Option<Vec<T>>
where
    I: Send,
    T: Send,
    F: Fn(I) -> T + Sync,
{
    let count = items.len();
    let mut left: Vec<(usize, I)> = items.into_iter().enumerate().collect();
    // Taken from the back: the first items first.
    left.reverse();
    let left = Mutex::new(left);
    let mut slots = Vec::with_capacity(count);
    slots.resize_with(count, || None);
    let results: Mutex<Vec<Option<T>>> = Mutex::new(slots);
    let work = || loop {
        let Some((i, item)) = left.lock().ok().and_then(|mut l| l.pop()) else {
            return;
        };
        let result = job(item);
        match results.lock() {
            Ok(mut r) => r[i] = Some(result),
            Err(_) => return,
        }
    };
    std::thread::scope(|scope| {
        for _ in 1..count {
            // A thread that does not start leaves its share to the others.
            let _ = std::thread::Builder::new().spawn_scoped(scope, work);
        }
        work();
    });
    results.into_inner().ok()?.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::run_each;
    use std::vec::Vec;

    #[test]
    fn every_item_once_in_order() {
        for n in [0usize, 1, 2, 7] {
            let items: Vec<usize> = (0..n).collect();
            let got = run_each(items, |i| i * i).unwrap();
            let want: Vec<usize> = (0..n).map(|i| i * i).collect();
            assert_eq!(got, want);
        }
    }

    #[test]
    fn mutable_parts_are_each_written() {
        let mut data = [0u32; 10];
        let parts: Vec<&mut [u32]> = data.chunks_mut(3).collect();
        let sums = run_each(parts, |p| {
            p.iter_mut().for_each(|x| *x += 1);
            p.len()
        })
        .unwrap();
        assert_eq!(sums, [3, 3, 3, 1]);
        assert!(data.iter().all(|&x| x == 1));
    }
}
