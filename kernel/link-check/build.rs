//! glibc's start-up code calls our `main` and supplies memcpy / memset.
fn main() {
    println!("cargo:rustc-link-arg-bins=-lc");
}
