//! Packs the Joe–Kuo D6 direction parameters (Joe and Kuo 2008, `new-joe-kuo-6.21201`, as the
//! `sobol` crate ships them; used here at build time only, so the library itself needs neither
//! it nor a decompressor) into `OUT_DIR/joe-kuo-d6.bits`: for every dimension from the second,
//! its degree `s` (5 bits), its polynomial's inner coefficients `a` (`s − 1` bits) and its
//! initial direction numbers `m₁ … m_s` (`m_k < 2^k`: `k` bits each), bits in order from the
//! first byte's lowest.

use sobol::params::JoeKuoD6;
use std::io::Write;

/// Bits appended to a byte vector, lowest first.
struct Bits {
    bytes: Vec<u8>,
    len: usize,
}

impl Bits {
    fn push(&mut self, value: u32, width: usize) {
        assert!(
            width == 32 || value >> width == 0,
            "{value} needs more than {width} bits"
        );
        for b in 0..width {
            if self.len.is_multiple_of(8) {
                self.bytes.push(0);
            }
            let bit = ((value >> b) & 1) as u8;
            *self.bytes.last_mut().unwrap() |= bit << (self.len % 8);
            self.len += 1;
        }
    }
}

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    let params = JoeKuoD6::extended();
    let mut bits = Bits {
        bytes: Vec::new(),
        len: 0,
    };
    for dim in &params.dim_params {
        let s = dim.m.len();
        bits.push(s as u32, 5);
        bits.push(dim.a, s - 1);
        for (k, &m) in dim.m.iter().enumerate() {
            bits.push(m, k + 1);
        }
    }
    let out = std::path::Path::new(&std::env::var("OUT_DIR").unwrap()).join("joe-kuo-d6.bits");
    std::fs::File::create(out)
        .and_then(|mut f| f.write_all(&bits.bytes))
        .unwrap();
}
