# styleerd-studio: the editor work defines it here.
