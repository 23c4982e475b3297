//! The sweeps spread over rayon's threads, one work item per direction of a
//! joint. A sweep poses the world sample by sample, so each worker sweeps on a
//! world of its own (a [`World::fork`]), taking the next item when it is done
//! with one: the cost of a direction varies by orders of magnitude, so a fixed
//! split would leave a thread idle. Each sweep starts from the reference, so its
//! result does not depend on which worker ran it or what that worker swept
//! before.

use super::world::World;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// `job(world, item)` for each of `items`, by as many workers as rayon has
/// threads (`RAYON_NUM_THREADS`), the first on `world` itself; the results
/// in the order of `items`.
pub fn on_forks<I: Sync, T: Send>(
    world: &mut World,
    items: &[I],
    job: impl Fn(&mut World, &I) -> T + Sync,
) -> Vec<T> {
    let workers = rayon::current_num_threads().min(items.len());
    if workers <= 1 {
        return items.iter().map(|item| job(world, item)).collect();
    }
    let mut forks: Vec<World> = (1..workers).map(|_| world.fork()).collect();
    let next = AtomicUsize::new(0);
    let done = Mutex::new(Vec::with_capacity(items.len()));
    rayon::scope(|s| {
        for w in std::iter::once(world).chain(forks.iter_mut()) {
            let (next, done, job) = (&next, &done, &job);
            s.spawn(move |_| {
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(item) = items.get(k) else { break };
                    let out = job(w, item);
                    // A poisoned lock only means another worker panicked; rayon
                    // passes that panic on once the scope ends.
                    let mut done = done.lock().unwrap_or_else(|e| e.into_inner());
                    done.push((k, out));
                }
            });
        }
    });
    let mut done = done.into_inner().unwrap_or_else(|e| e.into_inner());
    done.sort_by_key(|(k, _)| *k);
    done.into_iter().map(|(_, out)| out).collect()
}
