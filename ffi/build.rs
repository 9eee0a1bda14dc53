//! Writes `islets-config-version.cmake` into `OUT_DIR` for cargo-c to install beside
//! `cmake/islets-config.cmake`: the package version is the crate's, so the two never
//! disagree. Nothing else is generated (the header is committed: c_tests/gen_header.sh).

use std::{env, fs, path::Path};

fn main() {
    let version = env::var("CARGO_PKG_VERSION").expect("CARGO_PKG_VERSION");
    let pointer_bytes = env::var("CARGO_CFG_TARGET_POINTER_WIDTH")
        .ok()
        .and_then(|w| w.parse::<u32>().ok())
        .map_or(8, |bits| bits / 8);
    let text = format!(
        r#"# find_package(islets VERSION) for islets {version} (written by ffi/build.rs).
# Compatible: the same major version and no older than asked for; while the major is 0,
# also the same minor (semver's rule for 0.x). Unsuitable for a {pointer_bytes}-byte-pointer
# mismatch (the library is built for one target).
set(PACKAGE_VERSION "{version}")
set(PACKAGE_VERSION_COMPATIBLE FALSE)
set(PACKAGE_VERSION_EXACT FALSE)
string(REPLACE "." ";" _islets_v "${{PACKAGE_VERSION}}")
list(GET _islets_v 0 _islets_major)
list(GET _islets_v 1 _islets_minor)
if(NOT PACKAGE_FIND_VERSION VERSION_GREATER PACKAGE_VERSION
   AND PACKAGE_FIND_VERSION_MAJOR EQUAL _islets_major
   AND (_islets_major GREATER 0 OR PACKAGE_FIND_VERSION_MINOR EQUAL _islets_minor))
  set(PACKAGE_VERSION_COMPATIBLE TRUE)
endif()
if(PACKAGE_FIND_VERSION VERSION_EQUAL PACKAGE_VERSION)
  set(PACKAGE_VERSION_EXACT TRUE)
endif()
if(CMAKE_SIZEOF_VOID_P AND NOT CMAKE_SIZEOF_VOID_P EQUAL {pointer_bytes})
  set(PACKAGE_VERSION "${{PACKAGE_VERSION}} ({pointer_bytes}-byte pointers)")
  set(PACKAGE_VERSION_UNSUITABLE TRUE)
endif()
"#
    );
    let out = Path::new(&env::var("OUT_DIR").expect("OUT_DIR")).join("islets-config-version.cmake");
    fs::write(out, text).expect("write islets-config-version.cmake");
    println!("cargo::rerun-if-changed=build.rs");
}
