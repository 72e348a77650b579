"""Reading and writing orientation logs exactly, in bounded memory (over the Rust crate quat-io).

Formats: ``tum``, ``euroc``, ``kitti`` (+ a times file), ``px4`` (ulog2csv ``vehicle_attitude``),
``ulog`` (through pyulog, the optional ``quatkit[ulog]``), ``mcap`` (Foxglove's PoseInFrame and
FrameTransform schemas, the optional ``quatkit[foxglove]``: :func:`read_foxglove`,
:func:`write_foxglove`), ``rerun`` (Rerun ``.rrd`` recordings, to look at in 3D, the optional
``quatkit[rerun]``: :func:`write_rerun`, :func:`read_rerun`), ``csv`` (any header, columns mapped by
name), ``rosbag`` (ROS 1 bags, ROS 2 bags and MCAP files, decoded in Rust: :func:`read_rosbag`,
:func:`write_rosbag`, :func:`topics`) and ``parquet`` (pyarrow, the optional ``quatkit[parquet]``:
:func:`read_parquet`, :func:`write_parquet`). A :class:`Log` becomes an Arrow, polars or pandas
table without copying its buffers (:meth:`Log.to_arrow`, :func:`from_arrow`, :func:`read_many`:
:mod:`quatkit.io.frames`).

Times are int64 nanoseconds end to end, parsed from their decimal text without a float round trip
and written back as the shortest exact decimal; floats are parsed correctly rounded and written as
the shortest string that reads back to the same number. Files are read in blocks of 8 MiB (a longer
line is an error naming it) and written atomically.

>>> import quatkit.io as qio
>>> log = qio.read(qio.sample_path(), "tum")            # the bundled sample log
>>> log.t.dtype, log.q.shape                             # int64 ns; q as w, x, y, z
(dtype('int64'), (2000, 4))
>>> for chunk in qio.iter_chunks(qio.sample_path(), "tum"):   # streaming, bounded memory
...     pass
"""

from .bags import read_rosbag, topics, write_rosbag
from .formats import (
    FORMAT_DEFAULTS,
    FORMATS,
    TIME_DIGITS,
    FormatWriter,
    format_time_scalar,
    format_times,
    iter_chunks,
    parse_columns,
    parse_time_scalar,
    read,
    write,
)
from .foxglove import read_foxglove, write_foxglove
from .log import Chunk, Log, LogFormatError, collect
from .many import read_many
from .parquet import read_parquet, write_parquet
from .rrd import read_rerun, write_rerun
from .tables import from_arrow, from_pandas, from_polars


def sample_path() -> str:
    """Path of the bundled sample TUM log (2000 rows with real-world quirks)."""
    from importlib import resources

    return str(resources.files("quatkit.data").joinpath("sample.tum"))


__all__ = [
    "Chunk",
    "FORMATS",
    "FORMAT_DEFAULTS",
    "FormatWriter",
    "Log",
    "LogFormatError",
    "TIME_DIGITS",
    "collect",
    "format_time_scalar",
    "format_times",
    "from_arrow",
    "from_pandas",
    "from_polars",
    "iter_chunks",
    "parse_columns",
    "parse_time_scalar",
    "read",
    "read_foxglove",
    "read_many",
    "read_parquet",
    "read_rerun",
    "read_rosbag",
    "sample_path",
    "topics",
    "write",
    "write_foxglove",
    "write_parquet",
    "write_rerun",
    "write_rosbag",
]
