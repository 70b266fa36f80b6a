from upexdyn_mj.cli import console

console()
