//! One buffer cut into the vectors of a controller's evaluation: a law is a pure
//! function (`&self`), so it cannot keep buffers between calls, and a heap allocation
//! per vector (each nalgebra sum, difference and product of dynamic vectors) was most of
//! the Ch. 3 and Ch. 4 laws' cost beside their products (docs/performance.md, "Closed
//! loop"). One zeroed allocation per evaluation, cut into disjoint slices, serves them
//! all.

/// `buffer` cut into K disjoint consecutive slices of the given lengths, from its start
/// (panics when they do not fit).
pub(crate) fn carve<T, const K: usize>(buffer: &mut [T], lengths: [usize; K]) -> [&mut [T]; K] {
    let total: usize = lengths.iter().sum();
    assert!(
        total <= buffer.len(),
        "carve: {total} values asked of a buffer of {}",
        buffer.len()
    );
    let mut rest = buffer;
    std::array::from_fn(|k| {
        let (piece, after) = std::mem::take(&mut rest).split_at_mut(lengths[k]);
        rest = after;
        piece
    })
}

#[cfg(test)]
mod tests {
    use super::carve;

    /// The pieces have the lengths asked for, lie one after another from the start, and
    /// do not overlap: writing each piece's index into it fills the buffer in order.
    #[test]
    fn pieces_are_consecutive_disjoint_and_of_the_lengths_asked() {
        let mut buffer = vec![-1.0; 12];
        let pieces = carve(&mut buffer, [3, 0, 4, 2]);
        assert_eq!(pieces.map(|p| p.len()), [3, 0, 4, 2]);
        let mut buffer = vec![-1.0; 12];
        for (k, piece) in carve(&mut buffer, [3, 0, 4, 2]).into_iter().enumerate() {
            piece.fill(k as f64);
        }
        assert_eq!(
            buffer,
            [0.0, 0.0, 0.0, 2.0, 2.0, 2.0, 2.0, 3.0, 3.0, -1.0, -1.0, -1.0]
        );
    }

    #[test]
    #[should_panic(expected = "carve: 5 values asked of a buffer of 4")]
    fn too_much_is_refused() {
        let mut buffer = vec![0.0; 4];
        let _ = carve(&mut buffer, [2, 3]);
    }
}
