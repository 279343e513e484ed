//! macOS: the two darwin platforms, built on Linux without Apple's SDK, and the Mach-O fixes
//! that make the linked library the one an FMU ships.
//!
//! The library is compiled by Debian's Rust (std rebuilt from rust-web-src, as for Windows) and
//! linked by Zig (PyPI's `ziglang`) through `cargo-zigbuild`, which bring the libSystem stubs a
//! macOS link needs; both live in a venv of their own, [`TOOLS`], that `.ci/darwin-toolchain.sh`
//! installs with pinned versions. Zig's Mach-O linker writes an ad-hoc, linker-signed code
//! signature (which arm64 macOS requires) but ignores the exported-symbols list rustc gives it
//! and names the library by its build path. So [`finish`] edits the linked file: it keeps only
//! the FMI functions (`_fmi2*`, `_fmi3*`) in the export trie, which dyld's `dlsym` searches,
//! sets the install name to `@rpath/<modelIdentifier>.dylib`, and re-hashes the pages of the
//! code signature. The FMI 2.0 FMU's `binaries/darwin64` holds both architectures in one
//! universal file ([`universal`], `llvm-lipo-14`), whose slices are the FMI 3.0 FMU's files,
//! byte for byte (checked here), signatures included.

use crate::error::{Context, Error, Result};
use crate::package;
use crate::platform::{CargoInvocation, Platform, Toolchain};
use sha2::{Digest, Sha256};
use std::path::Path;

/// The darwin platforms; FMI 2.0 names one folder, `darwin64`, for both (section 2.3), which
/// gets a universal library of the two.
pub const PLATFORMS: [Platform; 2] = [
    Platform {
        name: "aarch64-darwin",
        aliases: &["aarch64-macos"],
        fmi2_folder: "darwin64",
        fmi3_folder: "aarch64-darwin",
        rust_target: "aarch64-apple-darwin",
        library_prefix: "lib",
        library_extension: "dylib",
        toolchain: Toolchain::Zig,
    },
    Platform {
        name: "x86_64-darwin",
        aliases: &["x86_64-macos"],
        fmi2_folder: "darwin64",
        fmi3_folder: "x86_64-darwin",
        rust_target: "x86_64-apple-darwin",
        library_prefix: "lib",
        library_extension: "dylib",
        toolchain: Toolchain::Zig,
    },
];

/// The venv with Zig and cargo-zigbuild (`.ci/darwin-toolchain.sh`).
pub const TOOLS: &str = "/opt/fibre-pendulum-darwin";
/// The script that installs [`TOOLS`] (with pip, pinned; `.ci/cross-toolchains.sh` calls it).
pub const TOOLS_SCRIPT: &str = ".ci/darwin-toolchain.sh";
/// Combines the two architectures into the universal FMI 2.0 library (Debian's llvm-14).
pub const LIPO: &str = "llvm-lipo-14";

/// The oldest macOS the library declares it runs on (`LC_BUILD_VERSION` minos):
/// 11.0 on arm64, the first macOS of Apple silicon; 10.12 on x86_64, the oldest that the std of
/// this Rust supports (rustc's default for the target since Rust 1.74).
pub fn deployment_target(platform: &Platform) -> &'static str {
    match platform.rust_target {
        "x86_64-apple-darwin" => "10.12",
        _ => "11.0",
    }
}

/// Whether the FMI 2.0 FMU carries `platform`'s library merged with others of its folder.
pub fn is_darwin(platform: &Platform) -> bool {
    platform.toolchain == Toolchain::Zig
}

/// What is missing of the darwin toolchain, as the packages or script that bring it.
pub fn missing(on_path: impl Fn(&str) -> bool) -> Vec<&'static str> {
    let tools = Path::new(TOOLS).join("bin");
    [
        (Path::new(crate::platform::DEBIAN_RUSTC).is_file(), "rustc-web"),
        (Path::new(crate::platform::DEBIAN_CARGO).is_file(), "cargo-web"),
        (Path::new(crate::platform::DEBIAN_STD_SOURCE).is_file(), "rust-web-src"),
        (on_path(LIPO), "llvm-14"),
        (
            tools.join("cargo-zigbuild").is_file() && tools.join("python-zig").is_file(),
            TOOLS_SCRIPT,
        ),
    ]
    .into_iter()
    .filter_map(|(found, what)| (!found).then_some(what))
    .collect()
}

/// Checks the darwin toolchain; the error says what to install.
pub fn check_toolchain(platform: &Platform, on_path: impl Fn(&str) -> bool) -> Result<()> {
    let missing = missing(on_path);
    if missing.is_empty() {
        return Ok(());
    }
    let (script, packages): (Vec<&str>, Vec<&str>) =
        missing.iter().partition(|m| **m == TOOLS_SCRIPT);
    let mut how =
        vec![format!("run `{}` (as root, or it uses sudo)", crate::platform::INSTALL_SCRIPT)];
    if !packages.is_empty() {
        how.push(format!("`apt-get install {}`", packages.join(" ")));
    }
    if !script.is_empty() {
        how.push(format!("`{TOOLS_SCRIPT}` (Zig and cargo-zigbuild from PyPI into {TOOLS})"));
    }
    Err(Error::new(format!(
        "the {} binary needs Debian's Rust 1.96 with its std source, {LIPO}, and Zig with \
         cargo-zigbuild, which are not all installed (missing: {}): {}",
        platform.name,
        missing.join(", "),
        how.join(", or ")
    )))
}

/// cargo-zigbuild with Debian's Rust and cargo, std rebuilt for the target.
pub fn cargo(platform: &Platform) -> CargoInvocation {
    let tools = Path::new(TOOLS).join("bin");
    // cargo-zigbuild runs `cargo` and finds Zig (`python3 -m ziglang`) on PATH: the venv's
    // python first, Debian's cargo before rustup's.
    let path = std::env::var("PATH").unwrap_or_default();
    let path = format!("{}:/usr/bin:{path}", tools.display());
    let rustflags =
        format!("CARGO_TARGET_{}_RUSTFLAGS", platform.rust_target.to_uppercase().replace('-', "_"));
    let env = [
        // Rust symbols hidden (the C-level FMI functions keep default visibility): Zig ignores
        // rustc's exported-symbols list, and this leaves the library's symbol table as ld64's
        // would (1,977 global symbols without it on arm64, 123 with it, the 119 FMI functions
        // and 4 of the linker and compiler-builtins, which finish() removes from the exports).
        (rustflags.as_str(), "-Zdefault-visibility=hidden"),
        ("PATH", path.as_str()),
        ("CARGO", crate::platform::DEBIAN_CARGO),
        ("RUSTC", crate::platform::DEBIAN_RUSTC),
        // -Zbuild-std is unstable; Debian's stable Rust allows it with this.
        ("RUSTC_BOOTSTRAP", "1"),
        // rustc strips Apple binaries with rust-objcopy, which Debian does not package; the
        // debug information stays in the object files anyway (macOS keeps no DWARF in a dylib).
        ("CARGO_PROFILE_RELEASE_STRIP", "false"),
        ("MACOSX_DEPLOYMENT_TARGET", deployment_target(platform)),
    ];
    CargoInvocation {
        program: tools.join("cargo-zigbuild").into(),
        args: vec![
            "--target".into(),
            platform.rust_target.into(),
            "-Zbuild-std=std,panic_unwind".into(),
        ],
        env: env.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect(),
    }
}

/// The prefixes of the symbols the library exports: the FMI functions (C names with Mach-O's
/// leading underscore). rustc's exported-symbols list, which Zig ignores, has exactly these.
const EXPORTED: [&str; 2] = ["_fmi2", "_fmi3"];

/// The shipped form of a linked darwin library of the model `model_identifier`: only the FMI
/// functions exported, the install name `@rpath/<model_identifier>.dylib`, and an ad-hoc code
/// signature of the edited file (in place of the linker's, or added where the linker wrote none:
/// Zig signs arm64 only, as Apple's ld64 does by default).
pub fn finish(linked: &[u8], model_identifier: &str) -> Result<Vec<u8>> {
    let file_name = format!("{model_identifier}.dylib");
    let mut bytes = linked.to_vec();
    let commands = MachO::parse(&bytes)?;
    let (id_offset, id_size) = commands.id_dylib.ok_or_else(|| Error::new("no LC_ID_DYLIB"))?;
    set_install_name(&mut bytes, id_offset, id_size, &format!("@rpath/{file_name}"))?;
    let (size_field, trie_offset, trie_size) =
        commands.exports.ok_or_else(|| Error::new("no export trie"))?;
    let trie = &bytes[trie_offset..trie_offset + trie_size];
    let kept: Vec<Export> = decode_trie(trie)?
        .into_iter()
        .filter(|e| EXPORTED.iter().any(|p| e.name.starts_with(p.as_bytes())))
        .collect();
    if kept.is_empty() {
        return Err(Error::new("the library exports no fmi2* or fmi3* function"));
    }
    let mut new_trie = encode_trie(&kept);
    if new_trie.len() > trie_size {
        return Err(Error::new("the pruned export trie is larger than the linked one"));
    }
    // ld64 pads the trie to 8 bytes; the rest of the old one stays as zeros no node points to.
    new_trie.resize(new_trie.len().next_multiple_of(8).min(trie_size), 0);
    bytes[trie_offset..trie_offset + new_trie.len()].copy_from_slice(&new_trie);
    bytes[trie_offset + new_trie.len()..trie_offset + trie_size].fill(0);
    put_u32(&mut bytes, size_field, new_trie.len() as u32);
    hide_symbols(&mut bytes, &commands)?;
    sign(bytes, &commands, &file_name)
}

/// The symbol table's external definitions that are not FMI functions (Zig leaves the linker's
/// `__mh_dylib_header` and `___dso_handle` and compiler-builtins' `___isOSVersionAtLeast` and
/// `___isPlatformVersionAtLeast` there) made local, as ld64 does with an exported-symbols
/// list: `N_PEXT` ("was a private external") instead of `N_EXT`, moved from the external
/// definitions to the end of the local ones (LC_DYSYMTAB keeps the three groups contiguous), and
/// the indirect symbol table renumbered to match. dyld looks symbols up in the export trie only;
/// this is for `nm -gU` and tools that read the symbol table.
fn hide_symbols(bytes: &mut [u8], macho: &MachO) -> Result<()> {
    const N_EXT: u8 = 0x01;
    const N_PEXT: u8 = 0x10;
    const INDIRECT_SYMBOL_LOCAL_OR_ABS: u32 = 0xc000_0000;
    let Some((symoff, nsyms)) = macho.symtab else { return Ok(()) }; // no symbols to hide
    let dy = macho.dysymtab.ok_or_else(|| Error::new("LC_SYMTAB without LC_DYSYMTAB"))?;
    let word = |bytes: &[u8], i: usize| u32_at(bytes, dy + 8 + 4 * i).map(|w| w as usize);
    let (nlocal, iext, next) = (word(bytes, 1)?, word(bytes, 2)?, word(bytes, 3)?);
    if word(bytes, 0)? != 0 || iext != nlocal || iext + next > nsyms {
        return Err(Error::new("LC_DYSYMTAB: the symbol groups are not in the usual order"));
    }
    if [7, 9, 11, 15].iter().map(|&i| word(bytes, i)).any(|n| n.is_ok_and(|n| n != 0)) {
        // ntoc, nmodtab, nextrefsyms, nextrel: tables of symbol indices not renumbered here.
        return Err(Error::new(
            "LC_DYSYMTAB: tables of contents, modules, external references \
            or relocations, which fmu-build does not renumber",
        ));
    }
    let strtab = macho.strtab.ok_or_else(|| Error::new("no string table"))?;
    let entry = |i: usize| symoff + 16 * i;
    let name = |bytes: &[u8], i: usize| -> Result<Vec<u8>> {
        let strx = u32_at(bytes, entry(i))? as usize;
        let names = bytes.get(strtab.0 + strx..strtab.0 + strtab.1).unwrap_or_default();
        Ok(names.iter().take_while(|&&b| b != 0).copied().collect())
    };
    let mut hidden = Vec::new();
    let mut kept = Vec::new();
    for i in iext..iext + next {
        let fmi =
            EXPORTED.iter().any(|p| name(bytes, i).is_ok_and(|n| n.starts_with(p.as_bytes())));
        if fmi {
            kept.push(i)
        } else {
            hidden.push(i)
        }
    }
    if hidden.is_empty() {
        return Ok(());
    }
    // new_index[old]: the locals, the hidden ones, the kept ones, the undefined ones.
    let order: Vec<usize> = hidden.iter().chain(&kept).copied().collect();
    let mut new_index: Vec<usize> = (0..nsyms).collect();
    for (k, &old) in order.iter().enumerate() {
        new_index[old] = iext + k;
    }
    let old: Vec<u8> = bytes[entry(iext)..entry(iext + next)].to_vec();
    for (k, &i) in order.iter().enumerate() {
        let at = entry(iext + k);
        let from = 16 * (i - iext);
        bytes[at..at + 16].copy_from_slice(&old[from..from + 16]);
        if k < hidden.len() {
            bytes[at + 4] = (bytes[at + 4] & !N_EXT) | N_PEXT;
        }
    }
    put_u32(bytes, dy + 12, (nlocal + hidden.len()) as u32);
    put_u32(bytes, dy + 16, (iext + hidden.len()) as u32);
    put_u32(bytes, dy + 20, kept.len() as u32);
    let (indirect, n_indirect) = (word(bytes, 12)?, word(bytes, 13)?);
    for k in 0..n_indirect {
        let at = indirect + 4 * k;
        let symbol = u32_at(bytes, at)?;
        if symbol & INDIRECT_SYMBOL_LOCAL_OR_ABS == 0 && (symbol as usize) < nsyms {
            put_u32(bytes, at, new_index[symbol as usize] as u32);
        }
    }
    Ok(())
}

/// The FMI 2.0 FMU's darwin64 library: the universal file of the darwin libraries among
/// `fmi2` (`None` if fewer than two), whose slices are checked to be those libraries unchanged.
pub fn universal(fmi2: &[package::Binary]) -> Result<Option<Vec<u8>>> {
    let thin: Vec<&[u8]> = fmi2.iter().filter(|b| is_darwin(b.platform)).map(|b| b.bytes).collect();
    if thin.len() < 2 {
        return Ok(None);
    }
    let dir = tempfile::tempdir().context("creating a directory for lipo")?;
    let mut command = std::process::Command::new(LIPO);
    command.arg("-create").arg("-output").arg(dir.path().join("universal.dylib"));
    for (i, bytes) in thin.iter().enumerate() {
        let path = dir.path().join(format!("{i}.dylib"));
        std::fs::write(&path, bytes).context(format!("writing {}", path.display()))?;
        command.arg(path);
    }
    let status = command.status().context(format!("cannot start {LIPO}"))?;
    if !status.success() {
        return Err(Error::new(format!("{LIPO} -create failed ({status})")));
    }
    let fat = std::fs::read(dir.path().join("universal.dylib")).context("reading lipo's output")?;
    let slices = fat_slices(&fat)?;
    let mut expected = thin.clone();
    let mut found = slices.clone();
    expected.sort();
    found.sort();
    if expected != found {
        return Err(Error::new(format!("{LIPO} changed the libraries it combined")));
    }
    Ok(Some(fat))
}

/// `fmi2` with its darwin libraries replaced by `universal` (in the first one's place).
pub fn merged<'a>(
    fmi2: &[package::Binary<'a>],
    universal: Option<&'a [u8]>,
) -> Vec<package::Binary<'a>> {
    let Some(universal) = universal else { return fmi2.to_vec() };
    let mut seen = false;
    fmi2.iter()
        .filter_map(|b| match (is_darwin(b.platform), seen) {
            (false, _) => Some(*b),
            (true, false) => {
                seen = true;
                Some(package::Binary { platform: b.platform, bytes: universal })
            }
            (true, true) => None,
        })
        .collect()
}

// ------------------------------------------------------------------------- Mach-O

const MH_MAGIC_64: u32 = 0xfeed_facf;
const MH_DYLIB: u32 = 6;
const CPU_TYPE_ARM64: u32 = 0x0100_000c;
const LC_SEGMENT_64: u32 = 0x19;
const LC_SYMTAB: u32 = 0x2;
const LC_DYSYMTAB: u32 = 0xb;
const LC_ID_DYLIB: u32 = 0xd;
const LC_CODE_SIGNATURE: u32 = 0x1d;
const LC_DYLD_INFO: u32 = 0x22;
const LC_DYLD_INFO_ONLY: u32 = 0x8000_0022;
const LC_DYLD_EXPORTS_TRIE: u32 = 0x8000_0033;
const FAT_MAGIC: u32 = 0xcafe_babe;

fn u32_at(bytes: &[u8], offset: usize) -> Result<u32> {
    bytes
        .get(offset..offset + 4)
        .map(|b| u32::from_le_bytes(b.try_into().unwrap()))
        .ok_or_else(|| Error::new(format!("Mach-O truncated at byte {offset}")))
}

fn put_u32(bytes: &mut [u8], offset: usize, value: u32) {
    bytes[offset..offset + 4].copy_from_slice(&value.to_le_bytes());
}

/// A segment's load command: where it is and what it maps.
#[derive(Debug, Clone, Copy)]
struct Segment {
    command: usize,
    fileoff: u64,
    filesize: u64,
}

/// What [`finish`] reads and edits of a dylib, as file offsets.
#[derive(Debug, Default)]
struct MachO {
    cputype: u32,
    ncmds: u32,
    sizeofcmds: usize,
    /// The lowest file offset of a section: the load commands may grow up to it.
    first_section: usize,
    text: Option<Segment>,
    linkedit: Option<Segment>,
    /// LC_ID_DYLIB: the command's offset and size.
    id_dylib: Option<(usize, usize)>,
    /// The export trie: the offset of its size field in the load command, its offset, its size.
    exports: Option<(usize, usize, usize)>,
    /// LC_CODE_SIGNATURE: the command's offset and the signature's offset.
    signature: Option<(usize, usize)>,
    /// LC_SYMTAB: the symbol table's offset and number of entries.
    symtab: Option<(usize, usize)>,
    /// LC_SYMTAB's string table: offset and size.
    strtab: Option<(usize, usize)>,
    /// LC_DYSYMTAB: the command's offset.
    dysymtab: Option<usize>,
}

impl MachO {
    /// Reads a thin 64-bit little-endian dylib (both darwin targets are).
    fn parse(bytes: &[u8]) -> Result<Self> {
        if u32_at(bytes, 0)? != MH_MAGIC_64 || u32_at(bytes, 12)? != MH_DYLIB {
            return Err(Error::new("not a 64-bit Mach-O dylib"));
        }
        let mut found = MachO {
            cputype: u32_at(bytes, 4)?,
            ncmds: u32_at(bytes, 16)?,
            sizeofcmds: u32_at(bytes, 20)? as usize,
            first_section: bytes.len(),
            ..MachO::default()
        };
        let in_file = |off: u32, size: u32| -> Result<(usize, usize)> {
            let (off, size) = (off as usize, size as usize);
            if off.checked_add(size).is_none_or(|end| end > bytes.len()) {
                return Err(Error::new("a load command points past the end of the file"));
            }
            Ok((off, size))
        };
        let u64_at = |at: usize| -> Result<u64> {
            Ok(u64::from(u32_at(bytes, at)?) | u64::from(u32_at(bytes, at + 4)?) << 32)
        };
        let mut offset = 32;
        for _ in 0..found.ncmds {
            let (cmd, size) = (u32_at(bytes, offset)?, u32_at(bytes, offset + 4)? as usize);
            if size < 8 || offset + size > bytes.len() {
                return Err(Error::new("a load command of bad size"));
            }
            match cmd {
                LC_SEGMENT_64 => {
                    let segment = Segment {
                        command: offset,
                        fileoff: u64_at(offset + 40)?,
                        filesize: u64_at(offset + 48)?,
                    };
                    match &bytes[offset + 8..offset + 24] {
                        b"__TEXT\0\0\0\0\0\0\0\0\0\0" => found.text = Some(segment),
                        b"__LINKEDIT\0\0\0\0\0\0" => found.linkedit = Some(segment),
                        _ => {}
                    }
                    for i in 0..u32_at(bytes, offset + 64)? as usize {
                        let section_offset = u32_at(bytes, offset + 72 + 80 * i + 48)? as usize;
                        if section_offset > 0 {
                            found.first_section = found.first_section.min(section_offset);
                        }
                    }
                }
                LC_ID_DYLIB => found.id_dylib = Some((offset, size)),
                LC_SYMTAB => {
                    let nsyms = u32_at(bytes, offset + 12)?;
                    let (off, _) = in_file(u32_at(bytes, offset + 8)?, nsyms.saturating_mul(16))?;
                    found.symtab = Some((off, nsyms as usize));
                    found.strtab =
                        Some(in_file(u32_at(bytes, offset + 16)?, u32_at(bytes, offset + 20)?)?);
                }
                LC_DYSYMTAB if size >= 80 => found.dysymtab = Some(offset),
                LC_DYLD_INFO | LC_DYLD_INFO_ONLY => {
                    let (off, len) =
                        in_file(u32_at(bytes, offset + 40)?, u32_at(bytes, offset + 44)?)?;
                    if len > 0 {
                        found.exports = Some((offset + 44, off, len));
                    }
                }
                LC_DYLD_EXPORTS_TRIE => {
                    let (off, len) =
                        in_file(u32_at(bytes, offset + 8)?, u32_at(bytes, offset + 12)?)?;
                    found.exports = Some((offset + 12, off, len));
                }
                LC_CODE_SIGNATURE => {
                    let (off, _) =
                        in_file(u32_at(bytes, offset + 8)?, u32_at(bytes, offset + 12)?)?;
                    found.signature = Some((offset, off));
                }
                _ => {}
            }
            offset += size;
        }
        Ok(found)
    }
}

/// Writes `name` into the LC_ID_DYLIB command at `offset` (of `size` bytes), in place.
fn set_install_name(bytes: &mut [u8], offset: usize, size: usize, name: &str) -> Result<()> {
    let name_offset = u32_at(bytes, offset + 8)? as usize;
    let room = size.saturating_sub(name_offset);
    if name.len() >= room {
        return Err(Error::new(format!(
            "install name {name} does not fit LC_ID_DYLIB ({room} bytes)"
        )));
    }
    let field = &mut bytes[offset + name_offset..offset + size];
    field.fill(0);
    field[..name.len()].copy_from_slice(name.as_bytes());
    Ok(())
}

const CSMAGIC_EMBEDDED_SIGNATURE: u32 = 0xfade_0cc0;
const CSMAGIC_CODEDIRECTORY: u32 = 0xfade_0c02;
/// CodeDirectory version with the executable-segment fields, as ld64 and Zig write it.
const CS_SUPPORTSEXECSEG: u32 = 0x20400;
/// Ad-hoc (no certificate), made at link time: what ld64 writes for a build nobody signed.
const CS_ADHOC: u32 = 0x2;
const CS_LINKER_SIGNED: u32 = 0x2_0000;
const CS_HASHTYPE_SHA256: u8 = 2;
const CODE_DIRECTORY_HEADER: usize = 88;

/// `bytes` with an ad-hoc code signature whose CodeDirectory (named `identifier`) holds the
/// SHA-256 of every page of the file below it (16 KiB pages on arm64, 4 KiB on x86_64, as
/// ld64), at the end of `__LINKEDIT`: the linker's signature replaced, or a new
/// LC_CODE_SIGNATURE command added in the padding after the load commands.
fn sign(mut bytes: Vec<u8>, macho: &MachO, identifier: &str) -> Result<Vec<u8>> {
    let linkedit = macho.linkedit.ok_or_else(|| Error::new("no __LINKEDIT segment"))?;
    let text = macho.text.ok_or_else(|| Error::new("no __TEXT segment"))?;
    if (linkedit.fileoff + linkedit.filesize) as usize != bytes.len() {
        return Err(Error::new("__LINKEDIT does not end the file"));
    }
    let code_limit = match macho.signature {
        Some((_, offset)) => offset,
        None => {
            let command = 32 + macho.sizeofcmds;
            if command + 16 > macho.first_section
                || bytes[command..command + 16].iter().any(|&b| b != 0)
            {
                return Err(Error::new("no room after the load commands for LC_CODE_SIGNATURE"));
            }
            put_u32(&mut bytes, command, LC_CODE_SIGNATURE);
            put_u32(&mut bytes, command + 4, 16);
            put_u32(&mut bytes, 16, macho.ncmds + 1);
            put_u32(&mut bytes, 20, (macho.sizeofcmds + 16) as u32);
            bytes.len().next_multiple_of(16)
        }
    };
    let command = match macho.signature {
        Some((command, _)) => command,
        None => 32 + macho.sizeofcmds,
    };
    let page_shift: u8 = if macho.cputype == CPU_TYPE_ARM64 { 14 } else { 12 };
    let n_code = code_limit.div_ceil(1 << page_shift);
    let hash_offset = CODE_DIRECTORY_HEADER + identifier.len() + 1;
    let cd_size = hash_offset + 32 * n_code;
    let size = (20 + cd_size).next_multiple_of(16);
    // The signature's own fields are known before the hashes: write them, then hash the pages.
    bytes.resize(code_limit, 0);
    put_u32(&mut bytes, command + 8, code_limit as u32);
    put_u32(&mut bytes, command + 12, size as u32);
    let linkedit_size = (code_limit + size) as u64 - linkedit.fileoff;
    put_u64(&mut bytes, linkedit.command + 48, linkedit_size);
    let vmsize = linkedit_size.next_multiple_of(1 << page_shift);
    let vmsize = vmsize.max(u64_le(&bytes, linkedit.command + 32));
    put_u64(&mut bytes, linkedit.command + 32, vmsize);
    let mut signature = Vec::with_capacity(size);
    for word in [CSMAGIC_EMBEDDED_SIGNATURE, (20 + cd_size) as u32, 1, 0, 20] {
        signature.extend_from_slice(&word.to_be_bytes());
    }
    for word in [
        CSMAGIC_CODEDIRECTORY,
        cd_size as u32,
        CS_SUPPORTSEXECSEG,
        CS_ADHOC | CS_LINKER_SIGNED,
        hash_offset as u32,
        CODE_DIRECTORY_HEADER as u32,
        0, // no special slots: no Info.plist, requirements or entitlements
        n_code as u32,
        code_limit as u32,
    ] {
        signature.extend_from_slice(&word.to_be_bytes());
    }
    signature.extend_from_slice(&[32, CS_HASHTYPE_SHA256, 0, page_shift]);
    signature.extend_from_slice(&[0; 16]); // spare2, scatterOffset, teamOffset, spare3
    for word in [0, text.fileoff, text.filesize, 0] {
        // codeLimit64 (unused below 4 GiB), execSegBase, execSegLimit, execSegFlags (a dylib)
        signature.extend_from_slice(&word.to_be_bytes());
    }
    signature.extend_from_slice(identifier.as_bytes());
    signature.push(0);
    for page in bytes.chunks(1 << page_shift) {
        signature.extend_from_slice(&Sha256::digest(page));
    }
    signature.resize(size, 0);
    bytes.extend_from_slice(&signature);
    Ok(bytes)
}

fn put_u64(bytes: &mut [u8], offset: usize, value: u64) {
    bytes[offset..offset + 8].copy_from_slice(&value.to_le_bytes());
}

fn u64_le(bytes: &[u8], offset: usize) -> u64 {
    u64::from_le_bytes(bytes[offset..offset + 8].try_into().unwrap())
}

/// The slices of a universal (fat) Mach-O file.
fn fat_slices(fat: &[u8]) -> Result<Vec<&[u8]>> {
    let be = |at: usize| {
        fat.get(at..at + 4)
            .map(|b| u32::from_be_bytes(b.try_into().unwrap()) as usize)
            .ok_or_else(|| Error::new("universal file truncated"))
    };
    if be(0)? != FAT_MAGIC as usize {
        return Err(Error::new("not a universal Mach-O file"));
    }
    (0..be(4)?)
        .map(|i| {
            let (offset, size) = (be(8 + 20 * i + 8)?, be(8 + 20 * i + 12)?);
            fat.get(offset..offset + size).ok_or_else(|| Error::new("slice out of range"))
        })
        .collect()
}

// ------------------------------------------------------------------------- export trie

/// One exported symbol: its name and its terminal information (flags, address, ...) as encoded.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Export {
    name: Vec<u8>,
    info: Vec<u8>,
}

fn uleb(bytes: &[u8], at: &mut usize) -> Result<u64> {
    let (mut value, mut shift) = (0u64, 0);
    loop {
        let byte = *bytes.get(*at).ok_or_else(|| Error::new("export trie truncated"))?;
        *at += 1;
        if shift > 63 {
            return Err(Error::new("export trie: ULEB128 too long"));
        }
        value |= u64::from(byte & 0x7f) << shift;
        shift += 7;
        if byte & 0x80 == 0 {
            return Ok(value);
        }
    }
}

fn put_uleb(out: &mut Vec<u8>, mut value: u64) {
    loop {
        let byte = (value & 0x7f) as u8;
        value >>= 7;
        if value == 0 {
            out.push(byte);
            return;
        }
        out.push(byte | 0x80);
    }
}

/// Every symbol of an export trie (dyld's format: a node is its terminal information's size
/// and bytes, a child count, and per child an edge label and the child's offset).
fn decode_trie(trie: &[u8]) -> Result<Vec<Export>> {
    let mut exports = Vec::new();
    let mut stack = vec![(0usize, Vec::new())];
    let mut visited = 0;
    while let Some((node, prefix)) = stack.pop() {
        visited += 1;
        if visited > trie.len() {
            return Err(Error::new("export trie has a cycle"));
        }
        let mut at = node;
        let info_size = uleb(trie, &mut at)? as usize;
        if info_size > 0 {
            let info = trie.get(at..at + info_size).ok_or_else(|| Error::new("trie truncated"))?;
            exports.push(Export { name: prefix.clone(), info: info.to_vec() });
        }
        at += info_size;
        let children = *trie.get(at).ok_or_else(|| Error::new("export trie truncated"))?;
        at += 1;
        for _ in 0..children {
            let end =
                trie[at..].iter().position(|&b| b == 0).ok_or_else(|| Error::new("trie label"))?;
            let mut name = prefix.clone();
            name.extend_from_slice(&trie[at..at + end]);
            at += end + 1;
            let child = uleb(trie, &mut at)? as usize;
            stack.push((child, name));
        }
    }
    exports.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(exports)
}

/// A node of the trie being built: terminal information and labelled children.
struct Node {
    info: Option<Vec<u8>>,
    children: Vec<(Vec<u8>, Node)>,
}

/// The radix tree of `exports` (sorted by name, unique), names relative to `depth`.
fn build_node(exports: &[Export], depth: usize) -> Node {
    let mut node = Node { info: None, children: Vec::new() };
    let mut rest = exports;
    if let Some(first) = rest.first().filter(|e| e.name.len() == depth) {
        node.info = Some(first.info.clone());
        rest = &rest[1..];
    }
    while let Some(first) = rest.first() {
        let byte = first.name[depth];
        let group = rest.iter().take_while(|e| e.name[depth] == byte).count();
        let (group, others) = rest.split_at(group);
        let last = &group[group.len() - 1].name;
        let common =
            first.name[depth..].iter().zip(&last[depth..]).take_while(|(a, b)| a == b).count();
        node.children
            .push((first.name[depth..depth + common].to_vec(), build_node(group, depth + common)));
        rest = others;
    }
    node
}

/// The export trie of `exports` (sorted by name, unique), nodes in preorder; the children's
/// offsets (ULEB128, whose length depends on them) are iterated to a fixed point, as ld64 does.
fn encode_trie(exports: &[Export]) -> Vec<u8> {
    let root = build_node(exports, 0);
    let mut nodes: Vec<&Node> = Vec::new();
    fn preorder<'a>(node: &'a Node, out: &mut Vec<&'a Node>) {
        out.push(node);
        for (_, child) in &node.children {
            preorder(child, out);
        }
    }
    preorder(&root, &mut nodes);
    let index = |node: &Node| nodes.iter().position(|n| std::ptr::eq(*n, node)).unwrap();
    let mut offsets = vec![0u64; nodes.len()];
    loop {
        let mut out = Vec::new();
        let mut moved = false;
        for (i, node) in nodes.iter().enumerate() {
            if offsets[i] != out.len() as u64 {
                offsets[i] = out.len() as u64;
                moved = true;
            }
            match &node.info {
                Some(info) => {
                    put_uleb(&mut out, info.len() as u64);
                    out.extend_from_slice(info);
                }
                None => out.push(0),
            }
            out.push(node.children.len() as u8);
            for (label, child) in &node.children {
                out.extend_from_slice(label);
                out.push(0);
                put_uleb(&mut out, offsets[index(child)]);
            }
        }
        if !moved {
            return out;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn export(name: &str, address: u64) -> Export {
        let mut info = vec![0]; // flags: a regular symbol
        put_uleb(&mut info, address);
        Export { name: name.as_bytes().to_vec(), info }
    }

    fn names(exports: &[Export]) -> Vec<String> {
        exports.iter().map(|e| String::from_utf8_lossy(&e.name).into_owned()).collect()
    }

    #[test]
    fn tries_round_trip_with_names_that_are_prefixes_of_others() {
        let mut exports = vec![
            export("_fmi2GetReal", 0x1000),
            export("_fmi2GetRealOutputDerivatives", 0x2000),
            export("_fmi2GetInteger", 0x3000),
            export("_fmi3GetFloat64", 0x4_0000),
            export("__RNvCs1_5model4step", 0x5000),
            export("_f", 0x6000),
        ];
        exports.sort_by(|a, b| a.name.cmp(&b.name));
        let trie = encode_trie(&exports);
        assert_eq!(decode_trie(&trie).unwrap(), exports);
        // The root's children start with distinct bytes (dyld follows the first matching edge).
        let root = build_node(&exports, 0);
        let firsts: Vec<u8> = root.children.iter().map(|(label, _)| label[0]).collect();
        assert_eq!(firsts, b"_");
        assert_eq!(decode_trie(&encode_trie(&exports[..1])).unwrap(), exports[..1]);
    }

    /// The fixture's symbol table: one local, three external definitions (one an FMI
    /// function), one undefined symbol; nlist_64 type N_SECT (| N_EXT) or N_UNDF | N_EXT.
    const SYMBOLS: [(&str, u8); 5] = [
        ("_local", 0x0e),
        ("___dso_handle", 0x0f),
        ("_fmi2DoStep", 0x0f),
        ("_helper", 0x0f),
        ("_free", 0x01),
    ];
    /// The fixture's indirect symbol table: `_free`, `_helper` and a local (no symbol).
    const INDIRECT: [u32; 3] = [4, 3, 0x8000_0000];

    /// A dylib of the layout Zig writes for x86_64: header, `__TEXT` (one section at 0x1000),
    /// LC_ID_DYLIB with a build path, LC_DYLD_INFO_ONLY, LC_SYMTAB, LC_DYSYMTAB, `__LINKEDIT`
    /// at 0x2000 with the export trie, [`SYMBOLS`], [`INDIRECT`] and the string table, ending
    /// the file; no code signature.
    fn dylib(exports: &[Export]) -> Vec<u8> {
        let mut trie = encode_trie(exports);
        trie.resize(trie.len().next_multiple_of(8), 0);
        let mut strings = vec![0u8];
        let mut symbols = Vec::new();
        for (name, n_type) in SYMBOLS {
            symbols.extend_from_slice(&(strings.len() as u32).to_le_bytes());
            symbols.extend_from_slice(&[n_type, 1, 0, 0]);
            symbols.extend_from_slice(&0x1100u64.to_le_bytes());
            strings.extend_from_slice(name.as_bytes());
            strings.push(0);
        }
        let symoff = 0x2000 + trie.len();
        let indirect = symoff + symbols.len();
        let stroff = indirect + 4 * INDIRECT.len();
        let mut linkedit = trie.clone();
        linkedit.extend_from_slice(&symbols);
        linkedit.extend(INDIRECT.iter().flat_map(|w| w.to_le_bytes()));
        linkedit.extend_from_slice(&strings);
        let mut bytes = vec![0u8; 32];
        put_u32(&mut bytes, 0, MH_MAGIC_64);
        put_u32(&mut bytes, 4, 0x0100_0007); // x86_64
        put_u32(&mut bytes, 12, MH_DYLIB);
        put_u32(&mut bytes, 16, 6);
        let segment = |name: &[u8], fileoff: u64, filesize: u64, sections: u32| {
            let mut cmd = Vec::new();
            let size = 72 + 80 * sections;
            cmd.extend_from_slice(&LC_SEGMENT_64.to_le_bytes());
            cmd.extend_from_slice(&size.to_le_bytes());
            cmd.extend_from_slice(&[name, &[0; 16][name.len()..]].concat());
            for value in [fileoff, 0x3000, fileoff, filesize] {
                cmd.extend_from_slice(&value.to_le_bytes()); // vmaddr, vmsize, fileoff, filesize
            }
            cmd.extend_from_slice(&[7, 0, 0, 0, 5, 0, 0, 0]);
            cmd.extend_from_slice(&sections.to_le_bytes());
            cmd.extend_from_slice(&[0; 4]);
            for _ in 0..sections {
                let mut section = vec![0u8; 80];
                section[..6].copy_from_slice(b"__text");
                section[16..22].copy_from_slice(b"__TEXT");
                section[48..52].copy_from_slice(&0x1000u32.to_le_bytes());
                cmd.extend_from_slice(&section);
            }
            cmd
        };
        bytes.extend(segment(b"__TEXT", 0, 0x2000, 1));
        let id = b"/build/target/release/deps/libm.dylib\0\0\0";
        for word in [LC_ID_DYLIB, 24 + id.len() as u32, 24, 0, 0x1_0000, 0x1_0000] {
            bytes.extend_from_slice(&word.to_le_bytes());
        }
        bytes.extend_from_slice(id);
        let mut info = [0u32; 12];
        (info[0], info[1], info[10], info[11]) = (LC_DYLD_INFO_ONLY, 48, 0x2000, trie.len() as u32);
        bytes.extend(info.iter().flat_map(|w| w.to_le_bytes()));
        let (nsyms, strsize) = (SYMBOLS.len() as u32, strings.len() as u32);
        for word in [LC_SYMTAB, 24, symoff as u32, nsyms, stroff as u32, strsize] {
            bytes.extend_from_slice(&word.to_le_bytes());
        }
        let mut dysymtab = [0u32; 20];
        dysymtab[..2].copy_from_slice(&[LC_DYSYMTAB, 80]);
        // ilocalsym, nlocalsym, iextdefsym, nextdefsym, iundefsym, nundefsym
        dysymtab[2..8].copy_from_slice(&[0, 1, 1, 3, 4, 1]);
        dysymtab[14..16].copy_from_slice(&[indirect as u32, INDIRECT.len() as u32]);
        bytes.extend(dysymtab.iter().flat_map(|w| w.to_le_bytes()));
        bytes.extend(segment(b"__LINKEDIT", 0x2000, linkedit.len() as u64, 0));
        let sizeofcmds = bytes.len() as u32 - 32;
        put_u32(&mut bytes, 20, sizeofcmds);
        bytes.resize(0x1000, 0);
        bytes.resize(0x2000, 0x90); // the "code"
        bytes.extend_from_slice(&linkedit);
        bytes
    }

    /// The symbol table of `bytes`: (name, n_type) in order, and LC_DYSYMTAB's first six
    /// fields and its indirect symbol table.
    fn symbol_table(bytes: &[u8]) -> (Vec<(String, u8)>, Vec<u32>, Vec<u32>) {
        let macho = MachO::parse(bytes).unwrap();
        let ((symoff, nsyms), (stroff, _)) = (macho.symtab.unwrap(), macho.strtab.unwrap());
        let symbols = (0..nsyms)
            .map(|i| {
                let strx = stroff + u32_at(bytes, symoff + 16 * i).unwrap() as usize;
                let end = strx + bytes[strx..].iter().position(|&b| b == 0).unwrap();
                (
                    String::from_utf8_lossy(&bytes[strx..end]).into_owned(),
                    bytes[symoff + 16 * i + 4],
                )
            })
            .collect();
        let dy = macho.dysymtab.unwrap();
        let fields = (0..6).map(|i| u32_at(bytes, dy + 8 + 4 * i).unwrap()).collect();
        let (indirect, n) = (u32_at(bytes, dy + 56).unwrap(), u32_at(bytes, dy + 60).unwrap());
        let table = (0..n).map(|k| u32_at(bytes, (indirect + 4 * k) as usize).unwrap()).collect();
        (symbols, fields, table)
    }

    #[test]
    fn finish_makes_the_other_external_definitions_local() {
        let shipped = finish(&dylib(&[export("_fmi2DoStep", 0x1100)]), "M").unwrap();
        let (symbols, fields, indirect) = symbol_table(&shipped);
        let expected = [
            ("_local", 0x0e),
            ("___dso_handle", 0x1e), // N_SECT | N_PEXT: "was a private external"
            ("_helper", 0x1e),
            ("_fmi2DoStep", 0x0f),
            ("_free", 0x01),
        ];
        let expected: Vec<(String, u8)> =
            expected.iter().map(|(n, t)| (n.to_string(), *t)).collect();
        assert_eq!(symbols, expected);
        // 3 locals from 0, 1 external definition from 3, 1 undefined from 4.
        assert_eq!(fields, [0, 3, 3, 1, 4, 1]);
        // `_helper` moved from index 3 to 2; `_free` and the local entry stay.
        assert_eq!(indirect, [4, 2, 0x8000_0000]);
        assert_eq!(signed_pages(&shipped), 3);
    }

    /// Reads the ad-hoc signature of `bytes` as a Mac would check it: every page hash.
    fn signed_pages(bytes: &[u8]) -> usize {
        let macho = MachO::parse(bytes).unwrap();
        let (_, offset) = macho.signature.expect("a code signature");
        let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
        assert_eq!(be(offset), CSMAGIC_EMBEDDED_SIGNATURE as usize);
        let cd = offset + be(offset + 16);
        assert_eq!(be(cd), CSMAGIC_CODEDIRECTORY as usize);
        assert_eq!(be(cd + 12), (CS_ADHOC | CS_LINKER_SIGNED) as usize);
        let (hashes, n_code, limit) = (cd + be(cd + 16), be(cd + 28), be(cd + 32));
        assert_eq!(limit, offset);
        let page = 1 << bytes[cd + 39];
        for k in 0..n_code {
            let hash = Sha256::digest(&bytes[k * page..((k + 1) * page).min(limit)]);
            assert_eq!(bytes[hashes + 32 * k..hashes + 32 * k + 32], hash[..], "page {k}");
        }
        n_code
    }

    #[test]
    fn finish_keeps_the_fmi_exports_sets_the_install_name_and_signs() {
        let mut exports = vec![
            export("_fmi2DoStep", 0x1100),
            export("_fmi3DoStep", 0x1200),
            export("__rust_alloc", 0x1300),
            export("___isOSVersionAtLeast", 0x1400),
        ];
        exports.sort_by(|a, b| a.name.cmp(&b.name));
        let linked = dylib(&exports);
        assert!(MachO::parse(&linked).unwrap().signature.is_none());
        let shipped = finish(&linked, "M").unwrap();
        let macho = MachO::parse(&shipped).unwrap();
        let (_, offset, size) = macho.exports.unwrap();
        let kept = decode_trie(&shipped[offset..offset + size]).unwrap();
        assert_eq!(names(&kept), ["_fmi2DoStep", "_fmi3DoStep"]);
        assert_eq!(kept[0].info, exports.iter().find(|e| e.name == b"_fmi2DoStep").unwrap().info);
        let (id, id_size) = macho.id_dylib.unwrap();
        let name = &shipped[id + 24..id + id_size];
        assert_eq!(&name[..name.iter().position(|&b| b == 0).unwrap()], b"@rpath/M.dylib");
        // 0x2000 bytes of commands and code and the trie, padded to 16: 3 pages of 4 KiB.
        assert_eq!(signed_pages(&shipped), 3);
        let linkedit = macho.linkedit.unwrap();
        assert_eq!((linkedit.fileoff + linkedit.filesize) as usize, shipped.len());
        // Finishing again replaces the signature by the same one: fmu-build may pack a library
        // it finished before.
        assert_eq!(finish(&shipped, "M").unwrap(), shipped);
    }

    #[test]
    fn finish_refuses_what_it_cannot_export_or_sign() {
        let exports = [export("_fmi2DoStep", 0x1100)];
        let none = dylib(&[export("_main", 0x1100)]);
        assert!(finish(&none, "M").unwrap_err().to_string().contains("no fmi2"));
        assert!(finish(b"\x7fELF", "M").is_err());
        let long = "M".repeat(40);
        assert!(finish(&dylib(&exports), &long).unwrap_err().to_string().contains("fit"));
        let mut trailing = dylib(&exports);
        trailing.push(0);
        let error = finish(&trailing, "M").unwrap_err().to_string();
        assert!(error.contains("does not end the file"), "{error}");
    }

    #[test]
    fn fat_files_are_split_into_their_slices() {
        let mut fat = Vec::new();
        for w in [FAT_MAGIC, 2, 7, 3, 64, 4, 2, 12, 0, 72, 3, 2] {
            fat.extend_from_slice(&w.to_be_bytes());
        }
        fat.resize(64, 0);
        fat.extend_from_slice(b"abcdefgh");
        fat.extend_from_slice(b"xyz");
        assert_eq!(fat_slices(&fat).unwrap(), [&b"abcd"[..], &b"xyz"[..]]);
        assert!(fat_slices(b"\xcf\xfa\xed\xfe").is_err());
    }

    #[test]
    fn deployment_targets_and_cargo_settings() {
        let [arm, intel] = &PLATFORMS;
        assert_eq!((deployment_target(arm), deployment_target(intel)), ("11.0", "10.12"));
        let cargo = cargo(intel);
        assert!(cargo.program.to_string_lossy().ends_with("/bin/cargo-zigbuild"));
        assert!(cargo.args.contains(&"x86_64-apple-darwin".to_string()));
        assert!(cargo.args.contains(&"-Zbuild-std=std,panic_unwind".to_string()));
        let target = ("MACOSX_DEPLOYMENT_TARGET".to_string(), "10.12".to_string());
        assert!(cargo.env.contains(&target), "{:?}", cargo.env);
        assert_eq!(arm.library_file("m"), "libm.dylib");
    }

    #[test]
    fn a_missing_darwin_toolchain_says_what_to_install() {
        let error = check_toolchain(&PLATFORMS[0], |_| false).unwrap_err().to_string();
        assert!(error.contains("llvm-14"), "{error}");
        assert!(error.contains(crate::platform::INSTALL_SCRIPT), "{error}");
    }
}
