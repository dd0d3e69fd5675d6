//! Arrays whose length comes from the input (a type count, a dump's atom count, a bin count): allocated with a
//! fallible reservation, so a size no machine can hold is an error with LAMMPS's words instead of an abort.
//! LAMMPS's counterpart is `Memory::smalloc` (`src/memory.cpp`): "Failed to allocate N bytes for array NAME".

/// The allocation an input asked for and the system refused (or that overflows an address).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("Failed to allocate {bytes} bytes for array {name}")]
pub struct AllocError {
    /// Wide enough for any product of two `usize` lengths, so the message says what was asked.
    pub bytes: u128,
    pub name: &'static str,
}

impl AllocError {
    pub fn of<T>(n: u128, name: &'static str) -> AllocError {
        AllocError { bytes: n.saturating_mul(std::mem::size_of::<T>().max(1) as u128), name }
    }
}

/// `n` copies of `value`, or the error naming the array when `n` elements cannot be had.
pub fn filled<T: Clone>(n: u128, value: T, name: &'static str) -> Result<Vec<T>, AllocError> {
    let mut v = reserved(n, name)?;
    // `reserved` proved that n fits a usize and is reserved.
    v.resize(n as usize, value);
    Ok(v)
}

/// An empty vector with room for `n` elements, or the error naming the array.
pub fn reserved<T>(n: u128, name: &'static str) -> Result<Vec<T>, AllocError> {
    let err = || AllocError::of::<T>(n, name);
    let len = usize::try_from(n).map_err(|_| err())?;
    // Beyond isize::MAX bytes `try_reserve_exact` refuses by itself; this keeps the byte count honest first.
    if (len as u128).saturating_mul(std::mem::size_of::<T>() as u128) > isize::MAX as u128 {
        return Err(err());
    }
    budget(err().bytes, name)?;
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| err())?;
    Ok(v)
}

/// Refuses `bytes` for the arrays `name` when the machine could not hold them now: more than its available
/// memory (`available_bytes`). The kernel grants a reservation far beyond that (it overcommits: 12 GB for
/// `create_atoms random 500000000` was granted on a 24 GB machine), and the run then filled it until the
/// out-of-memory killer stopped it, or another process; refused here, the count that asked is named at once.
/// Without /proc/meminfo only the reservation itself can refuse.
pub fn budget(bytes: u128, name: &'static str) -> Result<(), AllocError> {
    match available_bytes() {
        Some(free) if bytes > free => Err(AllocError { bytes, name }),
        _ => Ok(()),
    }
}

/// Memory the system could give now: `MemAvailable` plus `SwapFree` of Linux's /proc/meminfo (read at each call:
/// it is asked only before allocations whose size comes from the input).
pub fn available_bytes() -> Option<u128> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kb = |key: &str| -> Option<u128> {
        let line = text.lines().find(|l| l.starts_with(key))?;
        line[key.len()..].trim().trim_end_matches("kB").trim().parse().ok()
    };
    Some((kb("MemAvailable:")? + kb("SwapFree:").unwrap_or(0)) * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_size_no_machine_has_is_an_error_with_the_bytes_asked() {
        let e = filled(1u128 << 70, 0u32, "pair:setflag").unwrap_err();
        assert_eq!(e.to_string(), format!("Failed to allocate {} bytes for array pair:setflag", (1u128 << 70) * 4));
        assert!(reserved::<f64>(3_000_000_000_000_000_000, "dump").is_err());
        assert_eq!(filled(3, 1.5f64, "x").unwrap(), vec![1.5; 3]);
    }

    #[test]
    fn the_budget_is_the_memory_available_now() {
        let Some(free) = available_bytes() else { return };
        // Some memory is free on any machine running this test, and not 2^80 bytes of it.
        assert!(free > 0 && free < 1u128 << 80, "{free}");
        assert!(budget(free / 2, "half").is_ok());
        // Four times what was free a moment ago (the figure moves between two reads).
        let more = 4 * free + (1 << 34);
        assert_eq!(budget(more, "more").unwrap_err(), AllocError { bytes: more, name: "more" });
    }
}
