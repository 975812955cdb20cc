//! Byte-level mutations of a file for the parser property tests (models' and the
//! harness' `parsers_no_panic.rs` include this one file): flip bits of a byte, insert a
//! byte or delete one, at a position taken modulo the current length.

use proptest::prelude::*;

/// One edit of a byte string.
#[derive(Clone, Debug)]
pub enum Edit {
    Flip(usize, u8),
    Insert(usize, u8),
    Delete(usize),
}

/// Any edit.
pub fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 1..=255u8).prop_map(|(at, bits)| Edit::Flip(at, bits)),
        (any::<usize>(), any::<u8>()).prop_map(|(at, b)| Edit::Insert(at, b)),
        any::<usize>().prop_map(Edit::Delete),
    ]
}

/// `original` with `edits` applied in order.
pub fn mutate(original: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut b = original.to_vec();
    for e in edits {
        match *e {
            Edit::Flip(at, bits) if !b.is_empty() => {
                let n = b.len();
                b[at % n] ^= bits;
            }
            Edit::Insert(at, byte) => {
                let at = at % (b.len() + 1);
                b.insert(at, byte);
            }
            Edit::Delete(at) if !b.is_empty() => {
                let n = b.len();
                b.remove(at % n);
            }
            _ => {}
        }
    }
    b
}
