fn main() {
    eprintln!("vdyn: not built yet");
    std::process::exit(2);
}
