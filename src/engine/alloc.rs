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
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| err())?;
    Ok(v)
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
}
