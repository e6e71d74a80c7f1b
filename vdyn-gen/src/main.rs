fn main() {
    eprintln!("vdyn-gen: not built yet");
    std::process::exit(2);
}
