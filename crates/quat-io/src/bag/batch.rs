//! Chunks read ahead so that they decompress together, on all cores: the ROS 1 and MCAP readers
//! fill a [`Batch`] as they meet chunk records and, when it is full or a record outside a chunk
//! comes, decompress its slots in parallel and then visit their messages in file order.

/// Chunks held at most: enough to keep the cores busy.
const CHUNKS: usize = 16;

/// Compressed bytes held at most before the batch is decompressed (a chunk of up to
/// [`super::MAX_RECORD`] is a batch of its own). Chunks are 768 KiB by rosbag's default and a
/// few MB at most by MCAP writers' defaults.
const BYTES: usize = 32 << 20;

/// Slots of chunks in file order, reused from batch to batch (their buffers keep their
/// capacity); `used` of them hold chunks.
#[derive(Default)]
pub struct Batch<T> {
    slots: Vec<T>,
    used: usize,
    bytes: usize,
}

impl<T: Default> Batch<T> {
    /// The next free slot, for a chunk of `bytes` compressed bytes.
    pub fn slot(&mut self, bytes: usize) -> &mut T {
        if self.used == self.slots.len() {
            self.slots.push(T::default());
        }
        self.used += 1;
        self.bytes += bytes;
        &mut self.slots[self.used - 1]
    }

    /// Whether the batch should be decompressed now.
    pub fn full(&self) -> bool {
        self.used == CHUNKS || self.bytes >= BYTES
    }

    /// The chunks held, in file order; the batch is empty afterwards.
    pub fn take(&mut self) -> &mut [T] {
        let used = std::mem::take(&mut self.used);
        self.bytes = 0;
        &mut self.slots[..used]
    }
}
