//! The input layer: where the bytes come from. A stream that starts with the gzip magic 1f 8b is inflated,
//! whatever it is called (RIB-FACTS §2.5); multi-member gzip reads as one stream.

use flate2::bufread::MultiGzDecoder;
use std::fs::File;
use std::io::{self, BufReader, Cursor, Read};
use std::path::Path;

/// The bytes of a RIB stream, inflated when gzip.
pub struct Source {
    reader: Box<dyn Read>,
    gzip: bool,
}

impl Source {
    /// Sniffs the first two bytes of `reader`.
    pub fn new(mut reader: impl Read + 'static) -> io::Result<Source> {
        let mut magic = [0u8; 2];
        let mut n = 0;
        while n < 2 {
            match reader.read(&mut magic[n..]) {
                Ok(0) => break,
                Ok(k) => n += k,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(e),
            }
        }
        let whole = Cursor::new(magic[..n].to_vec()).chain(reader);
        if magic[..n] == [0x1f, 0x8b] {
            let inflate = MultiGzDecoder::new(BufReader::with_capacity(1 << 16, whole));
            return Ok(Source {
                reader: Box::new(inflate),
                gzip: true,
            });
        }
        Ok(Source {
            reader: Box::new(whole),
            gzip: false,
        })
    }

    /// Opens a file.
    pub fn open(path: &Path) -> io::Result<Source> {
        let f = File::open(path)?;
        if f.metadata()?.is_dir() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "is a directory",
            ));
        }
        Source::new(f)
    }

    /// Whether the stream was gzip.
    pub fn is_gzip(&self) -> bool {
        self.gzip
    }
}

impl Read for Source {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        self.reader.read(buf)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use flate2::write::GzEncoder;
    use flate2::Compression;
    use std::io::Write;

    fn gz(data: &[u8]) -> Vec<u8> {
        let mut e = GzEncoder::new(Vec::new(), Compression::default());
        e.write_all(data).unwrap();
        e.finish().unwrap()
    }

    fn read_all(s: &mut Source) -> Vec<u8> {
        let mut v = Vec::new();
        s.read_to_end(&mut v).unwrap();
        v
    }

    #[test]
    fn plain_bytes_pass_through() {
        for input in [&b""[..], b"W", b"WorldBegin\n", b"\x1f"] {
            let mut s = Source::new(input).unwrap();
            assert!(!s.is_gzip());
            assert_eq!(read_all(&mut s), input);
        }
    }

    #[test]
    fn gzip_is_inflated_by_its_magic() {
        let mut s = Source::new(Cursor::new(gz(b"WorldBegin\nWorldEnd\n"))).unwrap();
        assert!(s.is_gzip());
        assert_eq!(read_all(&mut s), b"WorldBegin\nWorldEnd\n");
    }

    #[test]
    fn multi_member_gzip_reads_as_one_stream() {
        let mut two = gz(b"WorldBegin\n");
        two.extend(gz(b"WorldEnd\n"));
        let mut s = Source::new(Cursor::new(two)).unwrap();
        assert_eq!(read_all(&mut s), b"WorldBegin\nWorldEnd\n");
    }

    #[test]
    fn corrupt_gzip_is_a_read_error() {
        let mut bad = gz(b"WorldBegin\n");
        let n = bad.len();
        bad[n / 2] ^= 0xff;
        bad.truncate(n - 3);
        let mut s = Source::new(Cursor::new(bad)).unwrap();
        let mut v = Vec::new();
        assert!(s.read_to_end(&mut v).is_err());
    }
}
