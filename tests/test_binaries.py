"""What the packaged shared libraries (binaries/linux64/<id>.so inside each target/fmu/<unit>.fmu)
need from the system and what they offer, read from their ELF tables with pyelftools:

- the glibc symbol versions they reference stay at or below GLIBC_FLOOR, so that the FMUs load
  on old distributions (scripts/build-fmus links them with Zig against glibc 2.17, the oldest
  that Rust supports; RHEL 8 has 2.28, RHEL 7 2.17), and they need no library but glibc's;
- every one of the 44 functions of fmi2Functions.h is exported, as a default-visibility
  function, and nothing else is exported but the packager's adcs_fmi2_model_description and
  fmi-sys' callback_log (see below);
- no mutable global data but what Rust's standard library keeps (panic count, thread ids,
  stderr lock, ...), CPU feature caches (std_detect, memchr, crc32fast) and the unwinder (LLVM
  libunwind's FDE cache, linked in by Zig): the export layer promises that every instance owns
  what it uses.

Run `pytest -s tests/test_binaries.py` to see the figures (versions, data per crate)."""

import io
import re
import zipfile

import pytest
from elftools.elf.constants import SH_FLAGS
from elftools.elf.elffile import ELFFile
from elftools.elf.gnuversions import GNUVerNeedSection

from conftest import UNITS, fmu_path

GLIBC_FLOOR = (2, 17)

# The 44 functions of fmi2Functions.h (FMI 2.0.4): common, Model Exchange, Co-Simulation.
FMI2_FUNCTIONS = """
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate
fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger
fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate
fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative
fmi2EnterEventMode fmi2NewDiscreteStates fmi2EnterContinuousTimeMode
fmi2CompletedIntegratorStep fmi2SetTime fmi2SetContinuousStates fmi2GetDerivatives
fmi2GetEventIndicators fmi2GetContinuousStates fmi2GetNominalsOfContinuousStates
fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives fmi2DoStep fmi2CancelStep
fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus fmi2GetStringStatus
""".split()

# Exported besides the FMI functions: the packager asks the library for its model description;
# fmi-sys (feature fmi2) defines `#[no_mangle] callback_log` for its C logger shim, which a
# cdylib exports although our units never call it.
EXTRA_EXPORTS = {"adcs_fmi2_model_description", "callback_log"}

# Libraries a glibc-only binary may need (glibc before 2.34 splits libc into these).
GLIBC_LIBRARIES = {"libc.so.6", "libm.so.6", "libpthread.so.0", "libdl.so.2", "librt.so.1",
                   "ld-linux-x86-64.so.2", "libgcc_s.so.1"}

# Mutable statics that may be there: Rust's runtime and what it pulls in (std_detect's CPU
# feature cache, memchr's function-pointer cache), crc32fast's CPU feature cache (1 byte, which
# SIMD kind the FMU-state checksum uses: the same value whoever writes it, no instance data), and
# the `log` crate that fmi-sys' logger shim links (its global logger, never set by our units).
ALLOWED_CRATES = {"std", "core", "alloc", "std_detect", "memchr", "crc32fast", "log", "compiler_builtins",
                  "panic_unwind", "unwind",
                  # LLVM's libunwind (C++), which Zig links statically in place of libgcc_s: its
                  # FDE cache and lock, shared by every panic in the library.
                  "libunwind"}
# Written by the C runtime files and the linker, or by rustc for weak linkage.
ALLOWED_PLAIN = re.compile(
    r"^(completed\.\d+|__dso_handle|__TMC_END__|__TMC_LIST__|DW\.ref\.rust_eh_personality|"
    r"_rust_extern_with_linkage_.*|_GLOBAL_OFFSET_TABLE_|_DYNAMIC)$")


def version_tuple(v):
    return tuple(int(x) for x in v.split("."))


class Binary:
    def __init__(self, unit):
        with zipfile.ZipFile(fmu_path(unit)) as z:
            names = [n for n in z.namelist() if n.startswith("binaries/")]
            self.platforms = sorted({n.split("/")[1] for n in names if n.count("/") >= 2 and n.split("/")[2]})
            self.data = z.read(f"binaries/linux64/{unit}.so")
        self.elf = ELFFile(io.BytesIO(self.data))

    def needed(self):
        dyn = self.elf.get_section_by_name(".dynamic")
        return [t.needed for t in dyn.iter_tags() if t.entry.d_tag == "DT_NEEDED"]

    def version_needs(self):
        """(library, version) pairs of .gnu.version_r: every versioned symbol the binary uses."""
        out = []
        for s in self.elf.iter_sections():
            if isinstance(s, GNUVerNeedSection):
                for verneed, auxs in s.iter_versions():
                    for aux in auxs:
                        out.append((verneed.name, aux.name))
        return out

    def dynamic_symbols(self):
        return list(self.elf.get_section_by_name(".dynsym").iter_symbols())

    def mutable_sections(self):
        """Indices of the sections written at run time: writable, allocated, and not in the
        PT_GNU_RELRO range (.data.rel.ro, .got, ... are read-only once relocated), plus the
        thread-local ones (.tdata, .tbss)."""
        relro = [(p["p_vaddr"], p["p_vaddr"] + p["p_memsz"]) for p in self.elf.iter_segments()
                 if p["p_type"] == "PT_GNU_RELRO"]
        out = {}
        for k, s in enumerate(self.elf.iter_sections()):
            f = s["sh_flags"]
            if not (f & SH_FLAGS.SHF_WRITE and f & SH_FLAGS.SHF_ALLOC) or s["sh_size"] == 0:
                continue
            a, b = s["sh_addr"], s["sh_addr"] + s["sh_size"]
            # The TLS template lies in RELRO, but each thread gets a writable copy of it.
            if not f & SH_FLAGS.SHF_TLS and any(lo <= a and b <= hi for lo, hi in relro):
                continue
            out[k] = s.name
        return out


_binaries = {}


def binary(unit):
    if unit not in _binaries:
        _binaries[unit] = Binary(unit)
    return _binaries[unit]


def crate_of(name):
    """The crate of a Rust symbol, legacy (_ZN3log6LOGGER...) or v0 (_RNv...Cs<hash>_3std...),
    or the outer namespace of a C++ one (_ZN9libunwind..., _ZZN9libunwind... for a local static)."""
    m = re.match(r"_ZZ?N(\d+)", name)
    if m:
        n = int(m.group(1))
        return name[m.end():m.end() + n]
    if name.startswith("_R"):
        m = re.search(r"C(?:s[0-9A-Za-z]*_)?(\d+)", name)
        if m:
            n = int(m.group(1))
            return name[m.end():m.end() + n]
    return None


@pytest.mark.parametrize("unit", UNITS)
def test_glibc_floor(unit):
    b = binary(unit)
    needs = b.version_needs()
    glibc = sorted({v for _, v in needs if v.startswith("GLIBC_")}, key=lambda v: version_tuple(v[6:]))
    assert glibc, f"{unit}: no GLIBC_ symbol versions at all; not a glibc binary?"
    top = glibc[-1]
    print(f"\n{unit}: needs {top} (versions {', '.join(glibc)}); libraries {', '.join(b.needed())}")
    assert version_tuple(top[6:]) <= GLIBC_FLOOR, (
        f"{unit}.so needs {top}, above the floor GLIBC_{'.'.join(map(str, GLIBC_FLOOR))}: it was not "
        "linked by Zig against the old glibc (see the warning of scripts/build-fmus; scripts/setup "
        "installs Zig and cargo-zigbuild into .venv)")
    other = sorted({v for _, v in needs if not v.startswith("GLIBC_")})
    assert not [v for v in other if not v.startswith("GCC_")], f"{unit}: unexpected symbol versions {other}"
    assert set(b.needed()) <= GLIBC_LIBRARIES, f"{unit}: needs {b.needed()}, expected only {sorted(GLIBC_LIBRARIES)}"
    # Symbols that are not versioned must be weak (optional at run time, e.g. gettid, statx).
    vsym = b.elf.get_section_by_name(".gnu.version")
    for k, s in enumerate(b.dynamic_symbols()):
        if s["st_shndx"] == "SHN_UNDEF" and s.name and vsym.get_symbol(k)["ndx"] in ("VER_NDX_GLOBAL", 1):
            assert s["st_info"]["bind"] == "STB_WEAK", f"{unit}: {s.name} is an unversioned strong import"


def test_only_linux64():
    for u in UNITS:
        assert binary(u).platforms == ["linux64"], f"{u}: binaries for {binary(u).platforms}"


@pytest.mark.parametrize("unit", UNITS)
def test_exports_every_fmi2_function(unit):
    assert len(FMI2_FUNCTIONS) == 44 and len(set(FMI2_FUNCTIONS)) == 44
    exported = {}
    for s in binary(unit).dynamic_symbols():
        if s["st_shndx"] != "SHN_UNDEF" and s["st_info"]["bind"] in ("STB_GLOBAL", "STB_WEAK") and s.name:
            exported[s.name] = s
    missing = [f for f in FMI2_FUNCTIONS if f not in exported]
    assert not missing, f"{unit}.so does not export {missing}"
    for f in FMI2_FUNCTIONS:
        s = exported[f]
        assert s["st_info"]["type"] == "STT_FUNC", f"{f} is {s['st_info']['type']}"
        assert s["st_other"]["visibility"] == "STV_DEFAULT", f"{f} is {s['st_other']['visibility']}"
    extra = sorted(set(exported) - set(FMI2_FUNCTIONS))
    print(f"\n{unit}: exports the 44 FMI 2.0 functions and {extra}")
    assert set(extra) <= EXTRA_EXPORTS, f"{unit}.so exports more than expected: {extra}"


@pytest.mark.parametrize("unit", UNITS)
def test_no_mutable_global_data_but_the_runtimes(unit):
    b = binary(unit)
    # Nothing mutable is exported (an importer could otherwise see or interpose it).
    sections = b.mutable_sections()
    exported = [s.name for s in b.dynamic_symbols()
                if s["st_shndx"] != "SHN_UNDEF" and s["st_info"]["type"] in ("STT_OBJECT", "STT_TLS")]
    assert not exported, f"{unit}.so exports data symbols {exported}"
    symtab = b.elf.get_section_by_name(".symtab")
    if symtab is None:
        pytest.skip(f"{unit}.so has no symbol table: only the exports were checked")
    per_crate, unexpected = {}, []
    for s in symtab.iter_symbols():
        if s["st_info"]["type"] not in ("STT_OBJECT", "STT_TLS", "STT_NOTYPE") or not s.name:
            continue
        if not isinstance(s["st_shndx"], int) or s["st_shndx"] not in sections:
            continue
        crate = crate_of(s.name)
        if crate in ALLOWED_CRATES:
            per_crate.setdefault(crate, [0, 0])
            per_crate[crate][0] += 1
            per_crate[crate][1] += s["st_size"]
        elif not ALLOWED_PLAIN.match(s.name):
            unexpected.append((s.name, sections[s["st_shndx"]], s["st_size"]))
    sizes = {name: b.elf.get_section(k)["sh_size"] for k, name in sections.items()}
    print(f"\n{unit}: mutable sections {sizes}; statics per crate (count, bytes) {per_crate}")
    assert not unexpected, f"{unit}.so has mutable statics outside Rust's runtime: {unexpected}"
